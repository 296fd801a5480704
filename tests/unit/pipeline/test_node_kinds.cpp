// The standard node kinds that load a face and extract its expressions, run on the shipped
// CANDIDE-3 face and checked against the same calls made directly.

#include <gtest/gtest.h>

#include "facemap/core/error.hpp"
#include "facemap/core/expression.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "shared_plugins.hpp"

namespace fm::pipeline {
namespace {

struct FaceToExpressions {
    NodeRegistry registry = standardNodeRegistry(fm::test::sharedPlugins());
    Graph graph{registry};
    NodeId face = graph.addNode(loadFaceKindId);
    NodeId extract = graph.addNode("extract");
    FaceToExpressions() { graph.connect({face, 0, extract, 0}); }
};

TEST(StandardNodeKinds, LoadFaceAndExtractGiveWhatTheEngineGivesDirectly) {
    FaceToExpressions pipeline;
    EXPECT_EQ(pipeline.graph.node(pipeline.face)->settings["face"], "candide3");
    pipeline.graph.setSetting(pipeline.extract, "intensities", nlohmann::json::array({0.5, 1.0}));
    Evaluator evaluator(pipeline.graph);
    ASSERT_TRUE(evaluator.run()) << evaluator.status(pipeline.extract).message;

    const LoadedFace direct = fm::test::sharedPlugins()->loadFace("candide3");
    const auto faceValue = evaluator.output(pipeline.face, 0);
    ASSERT_TRUE(faceValue.has_value());
    const FaceModel& model = faceModelOf(*faceValue);
    EXPECT_EQ(model.name, direct.model->name);
    EXPECT_EQ(model.vertexCount(), direct.model->vertexCount());
    EXPECT_EQ(model.parameterCount(), direct.model->parameterCount());
    ASSERT_NE(faceRegionsOf(*faceValue), nullptr);  // CANDIDE-3 ships its labels
    EXPECT_EQ(faceRegionsOf(*faceValue)->regions.size(), direct.regions->regions.size());

    ExtractionOptions options;
    options.intensities = {0.5, 1.0};
    const ExpressionSet expected = extractExpressions(*direct.model, options);
    const auto& set = evaluator.output(pipeline.extract, 0)->as<ExpressionSet>();
    ASSERT_EQ(set.size(), expected.size());
    EXPECT_EQ(set.size(), 2 * static_cast<int>(selectParameters(*direct.model, {}).size()));
    for (int e = 0; e < set.size(); ++e) {
        const auto index = static_cast<std::size_t>(e);
        EXPECT_EQ(set.expressions[index].parameter, expected.expressions[index].parameter);
        EXPECT_EQ(set.expressions[index].intensity, expected.expressions[index].intensity);
        EXPECT_TRUE(
            set.expressions[index].positions.isApprox(expected.expressions[index].positions));
    }
}

TEST(StandardNodeKinds, ParameterSelectorsNarrowTheExtraction) {
    FaceToExpressions pipeline;
    const LoadedFace direct = fm::test::sharedPlugins()->loadFace("candide3");
    const std::vector<int> expressive = selectParameters(*direct.model, {});
    ASSERT_FALSE(expressive.empty());
    const std::string name = direct.model->parameters[static_cast<std::size_t>(expressive[0])].name;
    pipeline.graph.setSetting(pipeline.extract, "parameters", nlohmann::json::array({name}));
    const std::vector<double> intensities{-1.0, 0.5, 1.0};
    pipeline.graph.setSetting(pipeline.extract, "intensities", intensities);
    Evaluator evaluator(pipeline.graph);
    ASSERT_TRUE(evaluator.run()) << evaluator.status(pipeline.extract).message;
    // One expression per intensity whose side of neutral has a range.
    const Parameter& parameter = direct.model->parameters[static_cast<std::size_t>(expressive[0])];
    int expected = 0;
    for (double fraction : intensities) {
        expected += (fraction > 0 ? parameter.maximum - parameter.neutral
                                  : parameter.neutral - parameter.minimum) > 0.0
                        ? 1
                        : 0;
    }
    ASSERT_GE(expected, 2);
    const auto& set = evaluator.output(pipeline.extract, 0)->as<ExpressionSet>();
    ASSERT_EQ(set.size(), expected);
    for (const Expression& expression : set.expressions) {
        EXPECT_EQ(expression.parameter, expressive[0]);
        EXPECT_GE(expression.intensity, parameter.minimum);
        EXPECT_LE(expression.intensity, parameter.maximum);
    }
}

TEST(StandardNodeKinds, BadSettingsFailTheNodeWithAMessageNamingThem) {
    {
        FaceToExpressions pipeline;
        pipeline.graph.setSetting(pipeline.face, "face", "no-such-face");
        Evaluator evaluator(pipeline.graph);
        EXPECT_FALSE(evaluator.run());
        EXPECT_EQ(evaluator.status(pipeline.face).state, NodeState::Failed);
        EXPECT_NE(evaluator.status(pipeline.face).message.find("no-such-face"), std::string::npos)
            << evaluator.status(pipeline.face).message;
        EXPECT_EQ(evaluator.status(pipeline.extract).message, "an upstream node failed");
    }
    {
        FaceToExpressions pipeline;
        pipeline.graph.setSetting(pipeline.extract, "parameters",
                                  nlohmann::json::array({"zzz-nothing*"}));
        Evaluator evaluator(pipeline.graph);
        EXPECT_FALSE(evaluator.run());
        EXPECT_EQ(evaluator.status(pipeline.face).state, NodeState::UpToDate);
        EXPECT_NE(evaluator.status(pipeline.extract).message.find("zzz-nothing*"),
                  std::string::npos)
            << evaluator.status(pipeline.extract).message;
    }
    {
        FaceToExpressions pipeline;
        pipeline.graph.setSetting(pipeline.extract, "intensities", nlohmann::json::array());
        Evaluator evaluator(pipeline.graph);
        EXPECT_FALSE(evaluator.run());
        EXPECT_NE(evaluator.status(pipeline.extract).message.find("intensity"), std::string::npos);
    }
    // A value of another port type is refused, not misread.
    EXPECT_THROW(static_cast<void>(faceModelOf(PortValue::make(PortType::Regions, 1))), Error);
}

}  // namespace
}  // namespace fm::pipeline
