// Region edits and picking maths, overrides, and the review of the shipped example pipeline
// (candide3 -> waters): its pairs agree with the engine's counts, the per-vertex error with
// fit_map, and an override is applied, survives a project save and reload, and is reported.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "facemap/core/error.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/pipeline/project.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/review/html_report.hpp"
#include "facemap/review/region_editing.hpp"
#include "facemap/review/review_data.hpp"
#include "shared_plugins.hpp"

namespace fm::review {
namespace {

RegionSet twoRegions() {
    RegionSet set;
    set.vertexCount = 10;
    addRegion(set, "mouth", {230, 60, 60});
    addRegion(set, "jaw", {60, 110, 230});
    return set;
}

TEST(RegionEditing, AddRenameRemoveAndTheirErrors) {
    RegionSet set = twoRegions();
    EXPECT_EQ(addVertices(set, "mouth", {3, 1, 3, 2}), 3);
    EXPECT_EQ(addVertices(set, "mouth", {2, 4}), 1);
    EXPECT_EQ(set.find("mouth")->vertices, (std::vector<int>{1, 2, 3, 4}));
    EXPECT_EQ(removeVertices(set, "mouth", {2, 9}), 1);
    EXPECT_EQ(set.find("mouth")->vertices, (std::vector<int>{1, 3, 4}));
    addVertices(set, "jaw", {3});
    EXPECT_EQ(regionsOfVertex(set, 3), (std::vector<std::string>{"mouth", "jaw"}));
    EXPECT_TRUE(regionsOfVertex(set, 0).empty());

    renameRegion(set, "jaw", "chin");
    ASSERT_NE(set.find("chin"), nullptr);
    EXPECT_EQ(set.find("chin")->vertices, (std::vector<int>{3}));
    EXPECT_THROW(renameRegion(set, "chin", "mouth"), Error);
    EXPECT_THROW(addRegion(set, "", {1, 2, 3}), Error);
    EXPECT_THROW(addRegion(set, "mouth", {1, 2, 3}), Error);
    try {
        addVertices(set, "mouth", {10});
        FAIL() << "vertex 10 of 10 accepted";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("regions/mouth/vertices"), std::string::npos)
            << error.what();
        EXPECT_NE(std::string(error.what()).find("vertex id 10"), std::string::npos);
    }
    removeRegion(set, "chin");
    EXPECT_EQ(set.regions.size(), 1u);
    EXPECT_THROW(removeRegion(set, "chin"), Error);
}

TEST(RegionEditing, NewColoursAreUnused) {
    RegionSet set = twoRegions();
    for (int i = 0; i < 14; ++i) {
        const RegionColour colour = nextRegionColour(set);
        for (const Region& region : set.regions) {
            EXPECT_NE(region.colour, colour) << "region " << i;
        }
        addRegion(set, "r" + std::to_string(i), colour);
    }
}

// A 10 x 10 lattice: vertex y * 10 + x at (x, y).
std::vector<Eigen::Vector2d> lattice() {
    std::vector<Eigen::Vector2d> points;
    for (int y = 0; y < 10; ++y) {
        for (int x = 0; x < 10; ++x) {
            points.emplace_back(x, y);
        }
    }
    return points;
}

TEST(Picking, BoxSelectsTheLatticePointsInsideEdgesIncluded) {
    const auto points = lattice();
    // x in 2..4, y in 2..3, corners given in either order.
    EXPECT_EQ(verticesInRectangle(points, {4.5, 3.5}, {1.5, 1.5}),
              (std::vector<int>{22, 23, 24, 32, 33, 34}));
    EXPECT_EQ(verticesInRectangle(points, {2, 2}, {3, 2}), (std::vector<int>{22, 23}));
    std::vector<bool> visible(100, true);
    visible[23] = false;
    EXPECT_EQ(verticesInRectangle(points, {2, 2}, {3, 2}, visible), (std::vector<int>{22}));
    EXPECT_TRUE(verticesInRectangle(points, {10.5, 0}, {11, 9}).empty());
}

TEST(Picking, BrushSelectsWithinTheRadius) {
    const auto points = lattice();
    EXPECT_EQ(verticesInCircle(points, {5, 5}, 1.0), (std::vector<int>{45, 54, 55, 56, 65}));
    EXPECT_EQ(verticesInCircle(points, {5, 5}, 1.5).size(), 9u);
    EXPECT_EQ(verticesInCircle(points, {5.5, 5.5}, 0.1).size(), 0u);
}

TEST(Overrides, FormatParseAndReplace) {
    const Override entry{"AUV10@0.5", {{"m3", 0.25}, {"jaw", 1.0 / 3.0}}};
    const std::string line = formatOverride(entry);
    EXPECT_EQ(line.substr(0, 19), "AUV10@0.5 -> m3=0.2");
    EXPECT_EQ(overrideLabel(line), "AUV10@0.5");
    const Override back = parseOverrideValues("AUV10@0.5", line.substr(line.find("->") + 2));
    EXPECT_EQ(back.values, entry.values);  // shortest round-trip numbers: exact
    EXPECT_TRUE(parseOverrideValues("x", "  ").values.empty());
    EXPECT_THROW((void)parseOverrideValues("x", "m3=abc"), Error);
    EXPECT_THROW((void)parseOverrideValues("x", "m3"), Error);

    std::vector<std::string> lines = withOverride({"a -> p=1", "b -> q=2"}, {"b", {{"q", 3}}});
    EXPECT_EQ(lines, (std::vector<std::string>{"a -> p=1", "b -> q=3"}));
    lines = withOverride(lines, {"c", {}});
    EXPECT_EQ(lines.back(), "c ->");
    EXPECT_EQ(withoutOverride(lines, "a"), (std::vector<std::string>{"b -> q=3", "c ->"}));
}

TEST(TrainingCurves, BestIsTheSmallestSwarmBest) {
    TrainingCurves curves;
    addTrainingEvent(
        curves,
        {{"region", "mouth"}, {"iteration", 1}, {"swarmBest", {3.0, 2.5}}, {"median", 2.75}});
    addTrainingEvent(curves,
                     {{"region", "jaw"}, {"iteration", 1}, {"swarmBest", {1.0}}, {"median", 1.0}});
    addTrainingEvent(
        curves,
        {{"region", "mouth"}, {"iteration", 2}, {"swarmBest", {2.0, 2.5}}, {"median", 2.25}});
    ASSERT_EQ(curves.size(), 2u);
    EXPECT_EQ(curves[0].first, "mouth");
    EXPECT_EQ(curves[0].second.best, (std::vector<double>{2.5, 2.0}));
    EXPECT_EQ(curves[0].second.median, (std::vector<double>{2.75, 2.25}));
    EXPECT_THROW(addTrainingEvent(curves, {{"region", "mouth"}}), Error);
}

TEST(Html, EscapesText) {
    EXPECT_EQ(escapeHtml("a<b & \"c\"'"), "a&lt;b &amp; &quot;c&quot;&#39;");
}

// ---------------------------------------------------------------------------------------
// The shipped example, run to its Review node.

struct Example {
    pipeline::NodeRegistry registry = pipeline::standardNodeRegistry(fm::test::sharedPlugins());
    pipeline::Graph graph{registry};
    pipeline::Evaluator evaluator{graph};
    pipeline::NodeId review = 0;

    explicit Example(
        const std::filesystem::path& project = std::filesystem::path(FACEMAP_RESOURCES) /
                                               "pipelines/candide3-to-waters.fmproj") {
        pipeline::loadProject(project, graph);
        review = findNodeOfKind(graph, "review");
    }
    ReviewSources run() {
        EXPECT_NE(review, 0);
        EXPECT_TRUE(evaluator.run({review})) << evaluator.status(review).message;
        return collectReviewSources(graph, evaluator, review);
    }
};

TEST(ExampleReview, PairsAgreeWithTheEngineCounts) {
    Example example;
    const ReviewSources sources = example.run();
    ASSERT_TRUE(sources.ready());
    ASSERT_NE(sources.analysisValue(), nullptr);
    ASSERT_NE(sources.sourceModel(), nullptr);
    EXPECT_EQ(sources.sourceModel()->name, "candide3");
    EXPECT_EQ(sources.targetModel()->name, "waters");
    EXPECT_EQ(sources.sourceExpressions()->faceName, "candide3");
    ASSERT_NE(sources.sourceRegions(), nullptr);

    const fec::MappingTable& table = sources.mapping().table;
    const auto pairs = regionPairs(table);
    ASSERT_EQ(pairs.size(), 4u);
    EXPECT_EQ(pairs[0].region, "mouth");
    for (std::size_t r = 0; r < pairs.size(); ++r) {
        const fec::FitnessParts& parts = table.regions[r].parts;
        EXPECT_EQ(static_cast<int>(pairs[r].mapped.size()), parts.m1 - parts.failedForward)
            << pairs[r].region;
        EXPECT_EQ(static_cast<int>(pairs[r].failed.size()), parts.failedForward);
        EXPECT_EQ(static_cast<int>(pairs[r].failedBackward.size()), parts.failedBackward);
        EXPECT_EQ(std::count(pairs[r].restored.begin(), pairs[r].restored.end(), true),
                  parts.nRestored)
            << pairs[r].region;
    }
}

TEST(ExampleReview, VertexErrorsAreFitMapsPerVertexTerms) {
    Example example;
    const ReviewSources sources = example.run();
    ASSERT_TRUE(sources.ready());
    const int vertexCount = sources.sourceModel()->vertexCount();
    for (const fec::RegionMapping& region : sources.mapping().table.regions) {
        fec::MappingTable one = sources.mapping().table;
        one.regions = {region};
        const Eigen::VectorXd errors =
            sourceVertexErrors(*sources.analysisValue(), one, vertexCount);
        ASSERT_EQ(errors.size(), vertexCount);
        double sum = 0.0;
        int counted = 0;
        for (int v = 0; v < vertexCount; ++v) {
            if (!std::isnan(errors[v])) {
                EXPECT_GE(errors[v], 0.0);
                sum += errors[v];
                ++counted;
            }
        }
        EXPECT_EQ(counted, region.sourceActiveVertices) << region.region;
        EXPECT_NEAR(sum / counted, region.parts.vertexErrorMean, 1e-9) << region.region;
    }
}

TEST(ExampleReview, OverrideIsAppliedSurvivesSaveAndReloadAndIsReported) {
    Example example;
    const ReviewSources before = example.run();
    ASSERT_TRUE(before.ready());
    const fec::MappingTable& table = before.mapping().table;
    ASSERT_FALSE(table.combined.empty());
    const std::string label = table.combined.front().source.label;
    const std::string parameter = table.targetParameters.at(1);
    example.graph.setSetting(example.review, "overrides",
                             withOverride({}, {label, {{parameter, 0.375}}}));
    const std::filesystem::path project =
        std::filesystem::path(FACEMAP_BINARY_DIR) / "tests/review-override.fmproj";
    pipeline::saveProject(project, example.graph);

    Example reloaded(project);
    const ReviewSources after = reloaded.run();
    ASSERT_TRUE(after.ready());
    const fec::CombinedMapping& row = after.mapping().table.combined.front();
    EXPECT_EQ(row.source.label, label);
    ASSERT_EQ(row.target.size(), 1u);
    EXPECT_EQ(row.target[0].first, parameter);
    EXPECT_EQ(row.target[0].second, 0.375);
    EXPECT_EQ(row.regions, (std::vector<std::string>{"override"}));
    EXPECT_EQ(after.mapping().overrides.size(), 1u);

    ReportContent content;
    content.overrides = after.mapping().overrides;
    const std::string html = htmlReport(after.mapping().table, content);
    std::size_t marked = 0;
    for (auto at = html.find("<tr class=\"override\">"); at != std::string::npos;
         at = html.find("<tr class=\"override\">", at + 1)) {
        ++marked;
    }
    EXPECT_EQ(marked, 1u);
    EXPECT_NE(html.find(parameter + " 0.38"), std::string::npos);
    // One combined row per source expression in the table.
    std::size_t rows = 0;
    const auto combined = html.find("<table id=\"combined\">");
    for (auto at = html.find("<tr", combined); at != std::string::npos;
         at = html.find("<tr", at + 1)) {
        ++rows;
    }
    EXPECT_EQ(rows, after.mapping().table.combined.size() + 1);  // + header
}

}  // namespace
}  // namespace fm::review
