// facemap cluster and facemap map, run as a user runs them (the real bin/facemap and the
// shipped candide3 and waters plugins).

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <filesystem>

#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/files.hpp"
#include "facemap_cli.hpp"

namespace {

using fm::test::CommandResult;

CommandResult facemap(const std::string& arguments) {
    return fm::test::runFacemap(arguments);
}

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "fec-cli";
    std::filesystem::create_directories(dir);
    return dir / name;
}

std::string write(const std::string& name, const std::string& text) {
    const auto path = scratch(name);
    fm::io::writeFileAtomically(path, text);
    return path.string();
}

TEST(CliCluster, PrintsTheCentresAsCsv) {
    // d = 0.5 with r = 1 in data units: one centre (see the Subclust hand cases).
    const auto data = write("two.csv", "x\n0\n0.5\n");
    const CommandResult run = facemap("cluster " + data + " --radius 1 --bounds none");
    EXPECT_EQ(run.exit, 0) << run.output;
    EXPECT_EQ(run.output, "row,x\n1,0\n");
    // d = 0.6: two centres, with their potentials and ratios on request.
    const auto far = write("far.csv", "0\n0.6\n");
    const CommandResult verbose = facemap("cluster " + far + " --radius 1 --bounds none --verbose");
    EXPECT_EQ(verbose.exit, 0) << verbose.output;
    EXPECT_EQ(verbose.output.rfind("row,x1,potential,ratio\n1,0,", 0), 0u) << verbose.output;
    EXPECT_NE(verbose.output.find("\n2,0.6,"), std::string::npos) << verbose.output;
}

TEST(CliCluster, ShapeAndBoundsOptionsReachTheClustering) {
    const auto data = write("clip.csv", "-5\n0.2\n0.4\n10\n");
    const CommandResult clipped = facemap("cluster " + data + " --radius 0.25 --bounds 0,1");
    EXPECT_EQ(clipped.exit, 0) << clipped.output;
    EXPECT_EQ(clipped.output.rfind("row,x1\n2,0.2\n4,10\n", 0), 0u) << clipped.output;
    const auto pair = write("pair.csv", "0\n0.5\n");
    EXPECT_EQ(facemap("cluster " + pair + " --radius 1 --bounds none --accept 0.4").output,
              "row,x1\n1,0\n2,0.5\n");
}

TEST(CliCluster, MalformedCsvNamesTheFileAndLine) {
    const auto data = write("bad.csv", "a,b\n1,2\n\n3,oops\n");
    const CommandResult run = facemap("cluster " + data + " --radius 0.5");
    EXPECT_EQ(run.exit, 1);
    EXPECT_NE(run.output.find("bad.csv:4: field 2 ('oops') is not a finite number"),
              std::string::npos)
        << run.output;
    const auto ragged = write("ragged.csv", "1,2\n3\n");
    EXPECT_NE(facemap("cluster " + ragged + " --radius 0.5")
                  .output.find("ragged.csv:2: has 1 values, expected 2"),
              std::string::npos);
    EXPECT_EQ(facemap("cluster " + data + " --radius -1").exit, 1);
    EXPECT_EQ(facemap("cluster " + ragged).exit, 2);  // --radius is required
}

TEST(CliMap, PrintsTheFitnessAndEveryPart) {
    const CommandResult run = facemap("map candide3 waters --region jaw");
    ASSERT_EQ(run.exit, 0) << run.output;
    for (const char* part :
         {"fitness ", "fit_map ", "fit_restored ", "2 x fit_lost ", "M1 16", "N_eb 20",
          "N_restored ", "per-vertex error: mean ", "unique mappings: ", "of 20",
          "failed source expressions", "AUV11_jaw_drop@0.5 -> jaw_rotation@0.5"}) {
        EXPECT_NE(run.output.find(part), std::string::npos) << part << "\n" << run.output;
    }
}

TEST(CliMap, WritesTheTableAsJsonAndCsvAndTheMatricesForReview) {
    const auto table = scratch("table.json");
    const auto csv = scratch("table.csv");
    const auto explain = scratch("explain");
    std::filesystem::remove_all(explain);
    const CommandResult run =
        facemap("map candide3 waters --region left_eyebrow --region right_eyebrow -o " +
                table.string() + " --csv " + csv.string() + " --explain " + explain.string());
    ASSERT_EQ(run.exit, 0) << run.output;
    const fm::fec::MappingTable loaded = fm::fec::loadMappingTable(table);
    ASSERT_EQ(loaded.regions.size(), 2u);
    EXPECT_EQ(loaded.sourceFace, "candide3");
    EXPECT_EQ(loaded.targetFace, "waters");
    EXPECT_EQ(loaded.regions[0].forward.size(), 24u);
    EXPECT_FALSE(loaded.combined.empty());
    EXPECT_EQ(fm::io::readFile(csv).rfind("region,direction,source,", 0), 0u);
    for (const char* file :
         {"README.txt", "left_eyebrow_forward_s_source.csv", "left_eyebrow_forward_centres.csv",
          "left_eyebrow_forward_W_target.csv", "right_eyebrow_backward_epts.csv"}) {
        EXPECT_TRUE(std::filesystem::exists(explain / file)) << file;
    }
    // The JSON on stdout is the same document.
    const CommandResult json = facemap("map candide3 waters --region left_eyebrow --json");
    ASSERT_EQ(json.exit, 0);
    EXPECT_NE(json.output.find("\"format\": \"facemap.mapping-table\""), std::string::npos);
    EXPECT_NE(json.output.find("\"uniqueMappings\": \""), std::string::npos);
}

TEST(CliMap, ParametersFromAFileChangeTheMapping) {
    fm::fec::MappingParameters zero;
    zero.forward.weights.fill(1.0);
    zero.backward = zero.forward;
    const auto file = scratch("zero-radii.json");
    fm::fec::saveMappingParameters(file, zero);
    const CommandResult self =
        facemap("map candide3 candide3 --region jaw --params " + file.string());
    ASSERT_EQ(self.exit, 0) << self.output;
    EXPECT_NE(self.output.find("N_restored 14"), std::string::npos) << self.output;  // 16 - 2
}

TEST(CliMap, TakesExpressionSetsAndRegionLabelsFromFiles) {
    const auto set = scratch("candide3-jaw-drop.json");
    ASSERT_EQ(facemap("extract candide3 -o " + set.string() + " --params 'AUV11*'").exit, 0);
    const std::string labels = FACEMAP_RESOURCES "/faces/candide3/candide3.regions.json";
    const CommandResult run = facemap("map - waters --region jaw --source-set " + set.string() +
                                      " --source-regions " + labels);
    ASSERT_EQ(run.exit, 0) << run.output;
    EXPECT_NE(run.output.find("M1 4,"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("AUV11_jaw_drop@1 -> jaw_rotation@"), std::string::npos);
    const CommandResult unlabelled =
        facemap("map - waters --region jaw --source-set " + set.string());
    EXPECT_EQ(unlabelled.exit, 1);
    EXPECT_NE(unlabelled.output.find("--source-regions"), std::string::npos) << unlabelled.output;
}

TEST(CliMap, ErrorsSayWhatIsWrong) {
    const CommandResult region = facemap("map candide3 waters --region nose");
    EXPECT_EQ(region.exit, 1);
    EXPECT_NE(region.output.find("has no region 'nose' (it has: mouth"), std::string::npos);
    EXPECT_EQ(facemap("map candide3 waters --region jaw --criterion sideways").exit, 2);
    EXPECT_EQ(facemap("map candide3 waters").exit, 2);  // --region is required
    const auto bad = write("bad-params.json",
                           "{\"format\": \"facemap.mapping-parameters\",\n"
                           " \"version\": 9}\n");
    const CommandResult params = facemap("map candide3 waters --region jaw --params " + bad);
    EXPECT_EQ(params.exit, 1);
    EXPECT_NE(params.output.find("version 9"), std::string::npos) << params.output;
}

}  // namespace
