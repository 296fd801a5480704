// The pipeline's Retarget clip node, run as the evaluator runs it.

#include <gtest/gtest.h>

#include <filesystem>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/fec/region_problem.hpp"
#include "facemap/pipeline/mapping_values.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/retarget/clip.hpp"

namespace {

using fm::pipeline::PortType;
using fm::pipeline::PortValue;

TEST(RetargetNode, WritesTheTargetClipOfTheShippedExample) {
    auto manager = std::make_shared<fm::PluginManager>();
    manager->loadDefaults();
    fm::LoadedFace candide = manager->loadFace("candide3");
    fm::LoadedFace waters = manager->loadFace("waters");
    const fm::ExpressionSet source = fm::extractExpressions(*candide.model, {});
    const fm::ExpressionSet target = fm::extractExpressions(*waters.model, {});
    fm::pipeline::MappingResult result;
    result.table.sourceFace = "candide3";
    result.table.targetFace = "waters";
    result.table.sourceParameters = source.parameterNames;
    result.table.targetParameters = target.parameterNames;
    const auto parameters = fm::fec::MappingParameters::manualDefaults();
    for (const char* region : {"mouth", "jaw"}) {
        const fm::fec::RegionProblem problem(source, *candide.regions->find(region), target,
                                             *waters.regions->find(region));
        result.table.regions.push_back(
            fm::fec::describeRegion(problem, parameters, problem.evaluate(parameters.position())));
    }
    result.table.combined =
        fm::fec::combineRegions(result.table.regions, result.table.targetParameters);

    const fm::pipeline::NodeRegistry registry = fm::pipeline::standardNodeRegistry(manager);
    const fm::pipeline::NodeKind* kind = registry.find("retarget");
    ASSERT_NE(kind, nullptr);
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "retarget-node";
    std::filesystem::remove_all(dir);
    nlohmann::json settings = kind->defaultSettings();
    settings["clip"] = std::string(FACEMAP_RESOURCES) + "/clips/candide3-talk.csv";
    settings["folder"] = dir.string();
    settings["name"] = "talk";
    std::vector<std::optional<PortValue>> inputs{
        PortValue::make(PortType::Review, std::move(result)),
        PortValue::make(PortType::Face, std::move(candide)),
        PortValue::make(PortType::Face, std::move(waters))};
    std::vector<std::string> logs;
    const fm::pipeline::NodeContext context{
        settings, inputs, {}, {}, [&](const std::string& line) { logs.push_back(line); }, {}};
    const auto outputs = kind->compute(context);
    EXPECT_TRUE(outputs.empty());
    const fm::retarget::Clip clip = fm::retarget::readClipCsv(dir / "talk.csv");
    EXPECT_EQ(clip.frameCount(), 91);
    const int jaw = clip.channelIndex("jaw_rotation");
    ASSERT_GE(jaw, 0);
    EXPECT_GT(clip.values.col(jaw).maxCoeff(), 0.5);
    EXPECT_TRUE(std::filesystem::exists(dir / "talk.gltf"));
    ASSERT_FALSE(logs.empty());
    EXPECT_NE(logs.back().find("switches"), std::string::npos);

    settings["clip"] = "";
    EXPECT_THROW((void)kind->compute(context), fm::Error);
}

}  // namespace
