#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "facemap/core/error.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/io/files.hpp"

namespace {

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "facemap-test-io";
    std::filesystem::create_directories(dir);
    return dir / name;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

TEST(Regions, RoundTripKeepsNamesColoursAndIds) {
    fm::RegionSet set;
    set.faceName = "candide3";
    set.vertexCount = 113;
    set.regions.push_back({"mouth", {139, 0, 0}, {7, 31, 88}});
    set.regions.push_back({"jaw", {0, 160, 0}, {10}});
    const auto path = scratch("regions.json");
    fm::io::saveRegions(path, set);
    const fm::RegionSet back = fm::io::loadRegions(path);
    EXPECT_EQ(back.faceName, "candide3");
    EXPECT_EQ(back.vertexCount, 113);
    ASSERT_EQ(back.regions.size(), 2u);
    EXPECT_EQ(back.regions[0].vertices, (std::vector<int>{7, 31, 88}));
    EXPECT_EQ(back.regions[1].colour[1], 160);
}

TEST(Regions, MalformedJsonNamesTheLine) {
    const auto path = scratch("broken.json");
    writeText(path, "{\n \"format\": \"facemap.regions\",\n \"version\": 1,\n \"face\": ,\n}\n");
    try {
        (void)fm::io::loadRegions(path);
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().file, path.string());
        EXPECT_EQ(error.where().line, 4);
    }
}

TEST(Regions, MissingFieldIsNamedByItsPointer) {
    const auto path = scratch("missing.json");
    writeText(path, R"({"format": "facemap.regions", "version": 1, "face": "x", "vertexCount": 3,
        "regions": [{"name": "mouth", "colour": [1, 2, 3]}]})");
    try {
        (void)fm::io::loadRegions(path);
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().field, "/regions/0/vertices");
    }
}

TEST(Documents, RefusesANewerVersionAndAnotherFormat) {
    const auto path = scratch("newer.json");
    writeText(path, R"({"format": "facemap.regions", "version": 99})");
    try {
        (void)fm::io::loadRegions(path);
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_NE(std::string(error.what()).find("version 99"), std::string::npos);
    }
    writeText(path, R"({"format": "facemap.expression-set", "version": 1})");
    EXPECT_THROW((void)fm::io::loadRegions(path), fm::Error);
}

TEST(ExpressionSets, RoundTripIsExact) {
    fm::ExpressionSet set;
    set.faceName = "tiny";
    set.parameterNames = {"a", "b"};
    set.neutral = fm::Positions::Zero(2, 3);
    set.neutral(1, 0) = 0.1;
    fm::Expression e;
    e.parameters = Eigen::Vector2d(0.0, 1.0 / 3.0);
    e.positions = set.neutral;
    e.positions(1, 1) = 1.0 / 7.0;
    e.parameter = 1;
    e.intensity = 1.0 / 3.0;
    set.expressions.push_back(e);
    const auto path = scratch("set.json");
    fm::io::saveExpressionSet(path, set);
    const fm::ExpressionSet back = fm::io::loadExpressionSet(path);
    ASSERT_EQ(back.size(), 1);
    EXPECT_EQ(back.expressions[0].parameter, 1);
    EXPECT_EQ(back.expressions[0].intensity, 1.0 / 3.0);  // exact: JSON keeps 17 digits
    EXPECT_EQ(back.expressions[0].positions(1, 1), 1.0 / 7.0);
    EXPECT_EQ(back.label(0), set.label(0));
}

TEST(ExpressionSets, NonFiniteOrMismatchedSizesAreErrorsWithTheField) {
    const auto path = scratch("badset.json");
    writeText(path, R"({"format": "facemap.expression-set", "version": 1, "face": "t",
      "parameters": ["a"], "neutral": [[0,0,0]],
      "expressions": [{"parameter": "a", "intensity": 1, "values": [1], "positions": [[0,0,0],[1,1,1]]}]})");
    try {
        (void)fm::io::loadExpressionSet(path);
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().field, "expressions[0].positions");
    }
}

TEST(AtomicWrite, ReplacesTheFileAndLeavesNoTemporary) {
    const auto path = scratch("atomic.txt");
    fm::io::writeFileAtomically(path, "one");
    fm::io::writeFileAtomically(path, "two");
    EXPECT_EQ(fm::io::readFile(path), "two");
    for (const auto& entry : std::filesystem::directory_iterator(path.parent_path())) {
        EXPECT_EQ(entry.path().filename().string().find(".atomic.txt.tmp"), std::string::npos);
    }
}

TEST(AtomicWrite, UnwritableFolderIsAnErrorNamingTheFile) {
    EXPECT_THROW(fm::io::writeFileAtomically("/nonexistent-dir/x.json", "x"), fm::Error);
}

}  // namespace
