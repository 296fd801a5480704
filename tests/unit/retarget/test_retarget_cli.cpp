// facemap retarget and facemap retarget-map, run as a user runs them (the real bin/facemap
// and the shipped candide3 and waters plugins).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/files.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/retarget/clip.hpp"
#include "facemap_cli.hpp"

namespace {

using fm::test::CommandResult;

CommandResult facemap(const std::string& arguments) {
    return fm::test::runFacemap(arguments);
}

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "retarget-cli";
    std::filesystem::create_directories(dir);
    return dir / name;
}

const std::string& table() {
    static const std::string path = [] {
        const std::string p = scratch("table.json").string();
        const auto run = facemap("map candide3 waters --region mouth --region jaw -o " + p);
        EXPECT_EQ(run.exit, 0) << run.output;
        return p;
    }();
    return path;
}

TEST(CliRetarget, RetargetsTheExampleClipToCsvAndGltf) {
    const std::string clip = FACEMAP_RESOURCES "/clips/candide3-talk.csv";
    const auto csv = scratch("talk.csv");
    const auto gltf = scratch("talk.gltf");
    const auto report = scratch("report.json");
    const auto run = facemap("retarget " + table() + " " + clip + " -o " + csv.string() + " -o " +
                             gltf.string() + " --report " + report.string());
    ASSERT_EQ(run.exit, 0) << run.output;
    EXPECT_NE(run.output.find("91 frames"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("91 baked per-frame morph targets"), std::string::npos);
    const auto result = fm::retarget::readClipCsv(csv);
    EXPECT_EQ(result.frameCount(), 91);
    EXPECT_EQ(result.channels.size(), 19u);  // every Waters parameter
    EXPECT_GT(result.values.col(result.channelIndex("jaw_rotation")).maxCoeff(), 0.5);
    EXPECT_NE(fm::io::readFile(report).find("\"switches\""), std::string::npos);
    // The glTF written on Waters reads back as a morph-weight clip of the same frames.
    EXPECT_EQ(fm::retarget::readClipGltf(gltf).frameCount(), 91);
}

TEST(CliRetarget, ReadsAGltfSourceClip) {
    // The example clip written as glTF on CANDIDE-3 (one morph target per unit) retargets to
    // the same target values as the CSV it came from, within float precision.
    const std::string clip = FACEMAP_RESOURCES "/clips/candide3-talk.csv";
    fm::PluginManager manager;
    manager.loadDefaults();
    const fm::LoadedFace candide = manager.loadFace("candide3");
    const auto sourceGltf = scratch("talk-candide3.gltf");
    (void)fm::retarget::writeClipGltf(sourceGltf, *candide.model, fm::retarget::readClipCsv(clip));
    const auto fromCsv = scratch("from-csv.csv");
    const auto fromGltf = scratch("from-gltf.csv");
    ASSERT_EQ(facemap("retarget " + table() + " " + clip + " -o " + fromCsv.string()).exit, 0);
    const auto run =
        facemap("retarget " + table() + " " + sourceGltf.string() + " -o " + fromGltf.string());
    ASSERT_EQ(run.exit, 0) << run.output;
    EXPECT_NE(run.output.find("3 of 3 channels"), std::string::npos) << run.output;
    const auto a = fm::retarget::readClipCsv(fromCsv);
    const auto b = fm::retarget::readClipCsv(fromGltf);
    ASSERT_EQ(a.frameCount(), b.frameCount());
    EXPECT_LT((a.values - b.values).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_GT(a.values.cwiseAbs().maxCoeff(), 0.1);
}

TEST(CliRetarget, BadClipsAndOutputsAreErrors) {
    const auto bad = scratch("bad.csv");
    fm::io::writeFileAtomically(bad, "time,AUV11_jaw_drop\n0,0\n0.1,oops\n");
    auto run =
        facemap("retarget " + table() + " " + bad.string() + " -o " + scratch("x.csv").string());
    EXPECT_EQ(run.exit, 1) << run.output;
    EXPECT_NE(run.output.find(bad.string() + ":3"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("column 2 ('AUV11_jaw_drop')"), std::string::npos) << run.output;
    const auto unrelated = scratch("unrelated.csv");
    fm::io::writeFileAtomically(unrelated, "time,nothing\n0,0\n");
    run = facemap("retarget " + table() + " " + unrelated.string() + " -o " +
                  scratch("x.csv").string());
    EXPECT_EQ(run.exit, 1) << run.output;
    EXPECT_NE(run.output.find("no column names a source parameter"), std::string::npos);
    run = facemap("retarget " + table() + " " + unrelated.string() + " -o x.fbx");
    EXPECT_EQ(run.exit, 1) << run.output;
    run = facemap("retarget " + table());
    EXPECT_EQ(run.exit, 2) << run.output;  // usage
}

TEST(CliRetargetMap, WritesATableTheRetargeterReads) {
    const auto out = scratch("penalised.json");
    const auto run =
        facemap("retarget-map candide3 waters --region jaw --switch-penalty 1 -o " + out.string());
    ASSERT_EQ(run.exit, 0) << run.output;
    const fm::fec::MappingTable t = fm::fec::loadMappingTable(out);
    ASSERT_EQ(t.regions.size(), 1u);
    EXPECT_EQ(t.regions[0].region, "jaw");
    EXPECT_FALSE(t.combined.empty());
}

}  // namespace
