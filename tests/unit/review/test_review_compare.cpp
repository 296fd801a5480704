// Two runs side by side without a GUI: rows matched by source expression, the rows that
// differ, the per-region numbers, where a second run's table is found, the training curves
// a PSO node's output keeps, and the side-by-side section of the HTML report. Every expected
// value below is worked out by hand from the small tables built here.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/review/html_report.hpp"
#include "facemap/review/review_data.hpp"

namespace fm::review {
namespace {

namespace fs = std::filesystem;

fec::ExpressionRef expression(int index, const std::string& parameter, double intensity) {
    fec::ExpressionRef ref;
    ref.expression = index;
    ref.parameter = parameter;
    ref.intensity = intensity;
    ref.label = parameter + "@" + (intensity == 1.0 ? "1" : "0.5");
    ref.values = {{parameter, intensity}};
    return ref;
}

fec::MappingPair pair(const fec::ExpressionRef& source, std::optional<fec::ExpressionRef> target) {
    return {source, std::move(target)};
}

fec::RegionMapping region(const std::string& name, double fitness,
                          std::vector<fec::MappingPair> forward) {
    fec::RegionMapping mapping;
    mapping.region = name;
    mapping.parts.fitness = fitness;
    mapping.forward = std::move(forward);
    return mapping;
}

// Run A: mouth s1->t1, s2 failed, s3->t2; jaw s5->t4. Run B: mouth s1->t1, s2->t3,
// s4->t2 (s3 not listed); no jaw; left_eyebrow s6->t5.
struct TwoRuns {
    fec::ExpressionRef s1 = expression(0, "lip", 0.5), s2 = expression(1, "lip", 1.0),
                       s3 = expression(2, "smile", 0.5), s4 = expression(3, "smile", 1.0),
                       s5 = expression(4, "jaw", 1.0), s6 = expression(5, "brow", 1.0);
    fec::ExpressionRef t1 = expression(0, "m1", 0.5), t2 = expression(1, "m2", 0.5),
                       t3 = expression(2, "m3", 1.0), t4 = expression(3, "m4", 1.0),
                       t5 = expression(4, "m5", 1.0);
    fec::MappingTable first, second;
    TwoRuns() {
        first.sourceFace = second.sourceFace = "src";
        first.targetFace = second.targetFace = "tgt";
        first.regions = {region("mouth", 2.5, {pair(s1, t1), pair(s2, std::nullopt), pair(s3, t2)}),
                         region("jaw", 1.25, {pair(s5, t4)})};
        second.regions = {region("mouth", 2.0, {pair(s1, t1), pair(s2, t3), pair(s4, t2)}),
                          region("left_eyebrow", 0.75, {pair(s6, t5)})};
    }
};

TEST(ComparePairs, RowsFollowTheFirstRunThenTheSecondsExtras) {
    const TwoRuns runs;
    const std::vector<RegionPairComparison> regions = comparePairs(runs.first, runs.second);
    ASSERT_EQ(regions.size(), 3u);
    EXPECT_EQ(regions[0].region, "mouth");
    EXPECT_EQ(regions[1].region, "jaw");
    EXPECT_EQ(regions[2].region, "left_eyebrow");

    const RegionPairComparison& mouth = regions[0];
    ASSERT_TRUE(mouth.first && mouth.second);
    EXPECT_DOUBLE_EQ(mouth.first->fitness, 2.5);
    EXPECT_DOUBLE_EQ(mouth.second->fitness, 2.0);
    ASSERT_EQ(mouth.rows.size(), 4u);
    const char* order[] = {"lip@0.5", "lip@1", "smile@0.5", "smile@1"};
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(mouth.rows[k].source.label, order[k]);
    }
    // s1: the same target in both runs.
    EXPECT_TRUE(mouth.rows[0].inFirst && mouth.rows[0].inSecond);
    EXPECT_EQ(mouth.rows[0].first->label, "m1@0.5");
    EXPECT_FALSE(mouth.rows[0].differs);
    // s2: failed in A, m3 in B.
    EXPECT_FALSE(mouth.rows[1].first.has_value());
    EXPECT_EQ(mouth.rows[1].second->label, "m3@1");
    EXPECT_TRUE(mouth.rows[1].differs);
    // s3: only A lists it; s4: only B.
    EXPECT_TRUE(mouth.rows[2].inFirst);
    EXPECT_FALSE(mouth.rows[2].inSecond);
    EXPECT_TRUE(mouth.rows[2].differs);
    EXPECT_FALSE(mouth.rows[3].inFirst);
    EXPECT_EQ(mouth.rows[3].second->label, "m2@0.5");
    EXPECT_TRUE(mouth.rows[3].differs);
    EXPECT_EQ(mouth.differing(), 3);

    // A region of one run only: its numbers are missing on the other side, every row differs.
    EXPECT_TRUE(regions[1].first.has_value());
    EXPECT_FALSE(regions[1].second.has_value());
    EXPECT_EQ(regions[1].differing(), 1);
    EXPECT_FALSE(regions[2].first.has_value());
    EXPECT_EQ(regions[2].rows.at(0).second->label, "m5@1");
    EXPECT_EQ(regions[2].differing(), 1);
}

TEST(ComparePairs, ARunAgainstItselfDiffersNowhere) {
    const TwoRuns runs;
    for (const RegionPairComparison& r : comparePairs(runs.first, runs.first)) {
        EXPECT_EQ(r.differing(), 0) << r.region;
    }
}

TEST(ComparePairs, SameLabelOtherValuesDiffers) {
    TwoRuns runs;
    fec::MappingTable changed = runs.first;
    changed.regions[0].forward[0].target->values = {{"m1", 0.5}, {"m2", 0.25}};
    const auto regions = comparePairs(runs.first, changed);
    EXPECT_TRUE(regions[0].rows[0].differs);
    EXPECT_EQ(regions[0].differing(), 1);
    EXPECT_FALSE(sameExpression(*runs.first.regions[0].forward[0].target,
                                *changed.regions[0].forward[0].target));
}

TEST(ComparisonTableFile, AFileAFolderWithMappingJsonOrWithOneTable) {
    const fs::path dir = fs::path(FACEMAP_BINARY_DIR) / "tests/review-compare-files";
    fs::remove_all(dir);
    fs::create_directories(dir / "run");
    fs::create_directories(dir / "named");
    fs::create_directories(dir / "empty");
    const TwoRuns runs;
    fec::saveMappingTable(dir / "run/mapping.json", runs.first);
    fec::saveMappingTable(dir / "named/other.json", runs.second);
    std::ofstream(dir / "named/notes.json") << "{\"format\": \"something-else\"}";
    EXPECT_EQ(comparisonTableFile(dir / "run/mapping.json"), dir / "run/mapping.json");
    EXPECT_EQ(comparisonTableFile(dir / "run"), dir / "run/mapping.json");
    EXPECT_EQ(comparisonTableFile(dir / "named"), dir / "named/other.json");
    EXPECT_THROW((void)comparisonTableFile(dir / "empty"), Error);
    EXPECT_THROW((void)comparisonTableFile(dir / "missing.json"), Error);
    fec::saveMappingTable(dir / "named/third.json", runs.first);
    try {
        (void)comparisonTableFile(dir / "named");
        FAIL() << "two tables in a folder are ambiguous";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("2 mapping tables"), std::string::npos);
    }
}

TEST(TrainingCurvesOf, ThePsoNodesHistoryInTableOrder) {
    pipeline::TrainedParameters trained;
    trained.history["jaw"] = {{1, 2}, {1.5, 1.25}, {1.75, 1.5}};
    trained.history["mouth"] = {{1}, {3.0}, {3.5}};
    pipeline::MappingResult reviewed;
    reviewed.table.regions = {region("mouth", 1, {}), region("jaw", 1, {})};
    ReviewSources sources;
    EXPECT_TRUE(trainingCurvesOf(sources).empty());
    sources.result = pipeline::PortValue::make(pipeline::PortType::Review, reviewed);
    sources.parameters = pipeline::PortValue::make(pipeline::PortType::Parameters, trained);
    const TrainingCurves curves = trainingCurvesOf(sources);
    ASSERT_EQ(curves.size(), 2u);
    EXPECT_EQ(curves[0].first, "mouth");
    EXPECT_EQ(curves[1].first, "jaw");
    EXPECT_EQ(curves[1].second.best, (std::vector<double>{1.5, 1.25}));
    EXPECT_EQ(curves[1].second.median, (std::vector<double>{1.75, 1.5}));
}

TEST(Html, SideBySideSectionMarksTheDifferingRows) {
    const TwoRuns runs;
    ReportContent content;
    ReportComparison comparison;
    comparison.caption = "seed 2";
    comparison.regions = comparePairs(runs.first, runs.second);
    comparison.rowImages = {{"compare/mouth-001.png", "compare/mouth-002.png"}};
    content.comparison = comparison;
    const std::string html = htmlReport(runs.first, content);
    EXPECT_NE(html.find("Side by side with seed 2"), std::string::npos);
    EXPECT_NE(html.find("mouth: 3 of 4 rows differ"), std::string::npos);
    EXPECT_NE(html.find("<img src=\"compare/mouth-002.png\""), std::string::npos);
    // Three differing mouth rows, one jaw row, one left_eyebrow row.
    std::size_t marked = 0;
    for (std::size_t at = html.find("<tr class=\"differs\">"); at != std::string::npos;
         at = html.find("<tr class=\"differs\">", at + 1)) {
        ++marked;
    }
    EXPECT_EQ(marked, 5u);
    EXPECT_NE(html.find("<td>lip@1</td><td>failed</td><td>m3 1.00</td>"), std::string::npos);
    EXPECT_NE(html.find("<td>smile@0.5</td><td>m2 0.50</td><td>(not in this run)</td>"),
              std::string::npos);
}

}  // namespace
}  // namespace fm::review
