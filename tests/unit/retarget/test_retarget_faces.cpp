// Retargeting on the shipped faces: CANDIDE-3 -> Waters with the manual parameters.

#include <gtest/gtest.h>

#include <filesystem>

#include "facemap/fec/mapping_table.hpp"
#include "facemap/fec/region_problem.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/retarget/clip.hpp"
#include "facemap/retarget/retargeter.hpp"
#include "facemap/retarget/temporal.hpp"

namespace {

using fm::retarget::Clip;
using fm::retarget::Retargeter;

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "retarget";
    std::filesystem::create_directories(dir);
    return dir / name;
}

struct Faces {
    fm::PluginManager manager;
    fm::LoadedFace candide;
    fm::LoadedFace waters;
    fm::fec::MappingTable table;
};

const Faces& faces() {
    static const Faces* f = [] {
        auto* faces = new Faces;
        faces->manager.loadDefaults();
        faces->candide = faces->manager.loadFace("candide3");
        faces->waters = faces->manager.loadFace("waters");
        const fm::ExpressionSet source = fm::extractExpressions(*faces->candide.model, {});
        const fm::ExpressionSet target = fm::extractExpressions(*faces->waters.model, {});
        fm::fec::MappingTable& t = faces->table;
        t.sourceFace = "candide3";
        t.targetFace = "waters";
        t.sourceParameters = source.parameterNames;
        t.targetParameters = target.parameterNames;
        const auto parameters = fm::fec::MappingParameters::manualDefaults();
        const auto position = parameters.position();
        for (const char* region : {"mouth", "jaw", "left_eyebrow", "right_eyebrow"}) {
            const fm::fec::RegionProblem problem(source, *faces->candide.regions->find(region),
                                                 target, *faces->waters.regions->find(region));
            t.regions.push_back(
                fm::fec::describeRegion(problem, parameters, problem.evaluate(position)));
        }
        t.combined = fm::fec::combineRegions(t.regions, t.targetParameters);
        return faces;
    }();
    return *f;
}

Retargeter retargeter() {
    return Retargeter(faces().table, fm::retarget::rangesOf(*faces().candide.model),
                      fm::retarget::rangesOf(*faces().waters.model));
}

// A jaw drop that opens to `peak` and closes again, `frames` frames at 30 fps.
Clip jawDropClip(int frames, double peak) {
    Clip clip;
    clip.channels = {"AUV11_jaw_drop"};
    clip.values.resize(frames, 1);
    for (int f = 0; f < frames; ++f) {
        clip.times.push_back(f / 30.0);
        clip.values(f, 0) = peak * std::sin(M_PI * f / (frames - 1));
    }
    return clip;
}

TEST(RetargetCandide3ToWaters, EveryCombinedRowIsReproducedExactly) {
    const Retargeter r = retargeter();
    const auto& table = faces().table;
    ASSERT_GT(table.combined.size(), 50u);
    const auto& targets = table.targetParameters;
    for (const fm::fec::CombinedMapping& row : table.combined) {
        if (row.source.parameter.empty()) {
            continue;
        }
        Eigen::VectorXd source =
            Eigen::VectorXd::Zero(static_cast<Eigen::Index>(table.sourceParameters.size()));
        const auto k = std::find(table.sourceParameters.begin(), table.sourceParameters.end(),
                                 row.source.parameter) -
                       table.sourceParameters.begin();
        source[k] = row.source.intensity;
        Eigen::VectorXd expected = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(targets.size()));
        for (const auto& [name, value] : row.target) {
            expected[std::find(targets.begin(), targets.end(), name) - targets.begin()] = value;
        }
        const Eigen::VectorXd got = r.apply(source);
        for (Eigen::Index x = 0; x < got.size(); ++x) {
            EXPECT_EQ(got[x], expected[x]) << row.source.label << " -> " << targets[x];
        }
    }
}

TEST(RetargetCandide3ToWaters, JawDropClipMovesTheJawAndNothingElse) {
    const Retargeter r = retargeter();
    const Clip clip = jawDropClip(61, 1.0);
    const Eigen::MatrixXd source =
        fm::retarget::channelsFor(clip, r.sourceParameters(), r.sourceNeutral());
    const auto& targets = r.targetParameters();
    const auto jaw = std::find(targets.begin(), targets.end(), "jaw_rotation") - targets.begin();
    ASSERT_LT(jaw, static_cast<long>(targets.size()));
    double peak = 0.0;
    for (int f = 0; f < clip.frameCount(); ++f) {
        const Eigen::VectorXd target = r.apply(source.row(f).transpose());
        peak = std::max(peak, target[jaw]);
        for (Eigen::Index x = 0; x < target.size(); ++x) {
            if (x != jaw) {
                EXPECT_EQ(target[x], 0.0) << "frame " << f << " moves " << targets[x];
            }
        }
        // The jaw opens with the source (both mouth and jaw map the jaw drop to it).
        EXPECT_EQ(target[jaw] > 0.0, clip.values(f, 0) > 0.0) << f;
    }
    EXPECT_GT(peak, 0.7);
    EXPECT_LE(peak, 1.0);
}

TEST(RetargetCandide3ToWaters, GltfOfALinearFaceReadsBackAsTheClip) {
    // CANDIDE-3's units are linear shapes: one morph target per channel, weights = values.
    const Clip clip = jawDropClip(16, 0.8);
    const auto path = scratch("candide-jaw.gltf");
    const auto info = fm::retarget::writeClipGltf(path, *faces().candide.model, clip);
    EXPECT_FALSE(info.baked);
    EXPECT_EQ(info.morphTargets, 1);
    const Clip back = fm::retarget::readClipGltf(path);
    ASSERT_EQ(back.channels, clip.channels);
    ASSERT_EQ(back.frameCount(), clip.frameCount());
    for (int f = 0; f < clip.frameCount(); ++f) {
        EXPECT_NEAR(back.times[static_cast<std::size_t>(f)],
                    clip.times[static_cast<std::size_t>(f)], 1e-6);
        EXPECT_NEAR(back.values(f, 0), clip.values(f, 0), 1e-7);
    }
}

TEST(RetargetCandide3ToWaters, GltfOfAMuscleFaceBakesOneTargetPerFrame) {
    const Retargeter r = retargeter();
    const Clip source = jawDropClip(5, 1.0);
    Clip target;
    target.channels = r.targetParameters();
    target.times = source.times;
    const Eigen::MatrixXd s =
        fm::retarget::channelsFor(source, r.sourceParameters(), r.sourceNeutral());
    target.values.resize(5, static_cast<Eigen::Index>(target.channels.size()));
    for (int f = 0; f < 5; ++f) {
        target.values.row(f) = r.apply(s.row(f).transpose()).transpose();
    }
    const auto path = scratch("waters-jaw.gltf");
    const auto info = fm::retarget::writeClipGltf(path, *faces().waters.model, target);
    EXPECT_TRUE(info.baked);
    EXPECT_EQ(info.morphTargets, 5);
    const Clip back = fm::retarget::readClipGltf(path);
    ASSERT_EQ(back.channels.size(), 5u);
    EXPECT_EQ(back.channels[2], "frame_2");
    for (int f = 0; f < 5; ++f) {
        for (int g = 0; g < 5; ++g) {
            EXPECT_EQ(back.values(f, g), f == g ? 1.0 : 0.0);
        }
    }
}

TEST(RetargetCandide3ToWaters, BadGltfClipsNameTheFile) {
    const auto path = scratch("no-animation.gltf");
    Clip still;
    still.channels = {"nothing_of_candide"};
    still.times = {0.0};
    still.values = Eigen::MatrixXd::Zero(1, 1);
    (void)fm::retarget::writeClipGltf(path, *faces().candide.model, still);
    try {
        (void)fm::retarget::readClipGltf(path);
        FAIL() << "read a glTF without animation";
    } catch (const fm::Error& e) {
        EXPECT_EQ(e.where().file, path.string());
    }
}

}  // namespace
