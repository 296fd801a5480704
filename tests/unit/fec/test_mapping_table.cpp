// The mapping table: combining regions (end of ALGORITHM.md §4) and its documents.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/files.hpp"
#include "synthetic_faces.hpp"

namespace {

using fm::fec::ExpressionRef;
using fm::fec::MappingPair;
using fm::fec::RegionMapping;

ExpressionRef ref(int index, const std::string& parameter, double value) {
    ExpressionRef r;
    r.expression = index;
    r.label = parameter + "@" + std::to_string(value);
    r.parameter = parameter;
    r.intensity = value;
    if (value != 0.0) {
        r.values = {{parameter, value}};
    }
    return r;
}

RegionMapping region(const std::string& name, std::vector<MappingPair> forward) {
    RegionMapping m;
    m.region = name;
    m.forward = std::move(forward);
    return m;
}

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "fec";
    std::filesystem::create_directories(dir);
    return dir / name;
}

TEST(CombineRegions, EachTargetParameterIsTheMeanOfItsNonZeroValues) {
    // The thesis's example: a target parameter used with 0, 0.5 and 0.25 combines to 0.375.
    const auto combined =
        fm::fec::combineRegions({region("a", {{ref(3, "brow_up", 1.0), ref(0, "lift", 0.5)}}),
                                 region("b", {{ref(3, "brow_up", 1.0), ref(1, "lift", 0.25)}}),
                                 region("c", {{ref(3, "brow_up", 1.0), ref(2, "smile", 0.75)}}),
                                 region("d", {{ref(3, "brow_up", 1.0), std::nullopt}})},
                                {"smile", "lift"});
    ASSERT_EQ(combined.size(), 1u);
    const auto& row = combined[0];
    EXPECT_EQ(row.source.expression, 3);
    EXPECT_EQ(row.regions, (std::vector<std::string>{"a", "b", "c"}));  // d failed
    ASSERT_EQ(row.target.size(), 2u);
    EXPECT_EQ(row.target[0].first, "smile");  // target parameter order
    EXPECT_EQ(row.target[0].second, 0.75);
    EXPECT_EQ(row.target[1].first, "lift");
    EXPECT_EQ(row.target[1].second, 0.375);
}

TEST(CombineRegions, ASourceEveryRegionFailedHasAnEmptyTarget) {
    const auto combined = fm::fec::combineRegions(
        {region("a", {{ref(0, "x", 1.0), std::nullopt}, {ref(1, "y", 1.0), ref(0, "t", 1.0)}})},
        {"t"});
    ASSERT_EQ(combined.size(), 2u);
    EXPECT_TRUE(combined[0].target.empty());
    EXPECT_TRUE(combined[0].regions.empty());
    EXPECT_EQ(combined[1].target.size(), 1u);
}

fm::fec::MappingTable tableOfTwoFaces() {
    const auto grid = fm::test::gridFace("grid");
    fm::Positions neutral(7, 3);
    for (int i = 0; i < 7; ++i) {
        neutral.row(i) << std::cos(0.5 * i), std::sin(0.7 * i), 0.0;
    }
    using V = Eigen::Vector3d;
    const auto other =
        fm::test::makeExpressionSet("other", neutral,
                                    {{"up", {{0, V(0, 0.4, 0)}, {1, V(0, 0.3, 0)}}},
                                     {"side", {{2, V(0.5, 0, 0)}, {3, V(0.4, 0.1, 0)}}},
                                     {"down", {{4, V(0, -0.5, 0)}, {5, V(0.1, -0.4, 0)}}}});
    fm::fec::MappingOptions options;
    options.memberships.directionZero = 70.0;
    fm::fec::MappingTable table;
    table.sourceFace = "grid";
    table.targetFace = "other";
    table.sourceParameters = grid.parameterNames;
    table.targetParameters = other.parameterNames;
    table.options = options;
    const auto parameters = fm::fec::MappingParameters::manualDefaults();
    for (const char* name : {"mouth", "jaw"}) {
        const fm::fec::RegionProblem problem(
            grid, fm::test::makeRegion(name, {0, 1, 2, 3, 5, 6, 7, 8}), other,
            fm::test::makeRegion(name, {0, 1, 2, 3, 4, 5, 6}), options);
        table.regions.push_back(
            fm::fec::describeRegion(problem, parameters, problem.evaluate(parameters.position())));
    }
    table.combined = fm::fec::combineRegions(table.regions, table.targetParameters);
    return table;
}

TEST(MappingTableDocument, SavesAndLoadsEverything) {
    const auto table = tableOfTwoFaces();
    const auto path = scratch("table.json");
    fm::fec::saveMappingTable(path, table);
    const auto loaded = fm::fec::loadMappingTable(path);
    EXPECT_EQ(fm::fec::mappingTableToJson(loaded), fm::fec::mappingTableToJson(table));
    EXPECT_EQ(loaded.options.memberships.directionZero, 70.0);
    EXPECT_EQ(loaded.options.memberships.left.a, -fm::fec::kInfinity);  // "-inf" survives
    ASSERT_EQ(loaded.regions.size(), 2u);
    EXPECT_EQ(loaded.regions[0].criterion, fm::fec::RejectionCriterion::Neutral);  // mouth
    EXPECT_EQ(loaded.regions[1].criterion, fm::fec::RejectionCriterion::Angle);
    EXPECT_EQ(loaded.regions[0].parts.fitness, table.regions[0].parts.fitness);
    EXPECT_EQ(loaded.regions[0].forward.size(), 20u);
    const std::string text = fm::io::readFile(path);
    EXPECT_NE(text.find("\"format\": \"facemap.mapping-table\""), std::string::npos);
    EXPECT_NE(text.find("\"uniqueMappings\""), std::string::npos);
}

TEST(MappingTableDocument, ParametersComeBackFromATableOrTheirOwnDocument) {
    const auto table = tableOfTwoFaces();
    const auto path = scratch("table-for-parameters.json");
    fm::fec::saveMappingTable(path, table);
    const auto fromTable = fm::fec::loadMappingParameters(path, "jaw");
    EXPECT_EQ(fromTable.position(), fm::fec::MappingParameters::manualDefaults().position());
    EXPECT_THROW((void)fm::fec::loadMappingParameters(path), fm::Error);  // two regions: which?
    fm::fec::MappingParameters p = fm::fec::MappingParameters::manualDefaults();
    p.backward.weights[10] = -0.25;
    p.forward.dynamicRadius = 0.125;
    const auto own = scratch("parameters.json");
    fm::fec::saveMappingParameters(own, p);
    EXPECT_EQ(fm::fec::loadMappingParameters(own).position(), p.position());
}

TEST(MappingTableDocument, BadParametersNameTheField) {
    const auto path = scratch("bad-parameters.json");
    fm::io::writeFileAtomically(path,
                                "{\"format\": \"facemap.mapping-parameters\", \"version\": 1,\n"
                                " \"forward\": {\"w_left\": 1, \"w_sideways\": 2}}\n");
    try {
        (void)fm::fec::loadMappingParameters(path);
        FAIL() << "no error";
    } catch (const fm::Error& e) {
        EXPECT_NE(std::string(e.what()).find("/forward/w_sideways"), std::string::npos) << e.what();
    }
    fm::io::writeFileAtomically(path,
                                "{\"format\": \"facemap.mapping-parameters\", \"version\": 1,\n"
                                " \"position\": [1, 2,\n 3 x]}\n");
    try {
        (void)fm::fec::loadMappingParameters(path);
        FAIL() << "no error";
    } catch (const fm::Error& e) {
        EXPECT_NE(std::string(e.what()).find(":3"), std::string::npos) << e.what();  // the line
    }
}

TEST(MappingTableCsv, OneLinePerPairAndPerCombinedValue) {
    const auto table = tableOfTwoFaces();
    const std::string csv = fm::fec::mappingTableToCsv(table);
    std::size_t lines = 0;
    for (char c : csv) {
        lines += c == '\n';
    }
    std::size_t expected = 1;  // header
    for (const auto& r : table.regions) {
        expected += r.forward.size() + r.backward.size();
    }
    for (const auto& c : table.combined) {
        expected += c.target.empty() ? 1 : c.target.size();
    }
    EXPECT_EQ(lines, expected);
    EXPECT_EQ(csv.rfind("region,direction,source,source_parameter,source_intensity,target,", 0),
              0u);
    EXPECT_NE(csv.find("\nmouth,forward,raise_bottom@0.25,raise_bottom,0.25,"), std::string::npos);
}

}  // namespace
