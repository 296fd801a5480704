// facemap report on the shipped example: report.html, the reviewed tables and one image per
// mapped pair, checked against the table the command wrote.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/render/image.hpp"

namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

int facemap(const std::string& arguments, const fs::path& log) {
    const std::string command =
        FACEMAP_BINARY_DIR "/bin/facemap " + arguments + " > " + log.string() + " 2>&1";
    return WEXITSTATUS(std::system(command.c_str()));
}

TEST(ReportCli, WritesTheReportTablesAndEveryPairImage) {
    const fs::path out = fs::path(FACEMAP_BINARY_DIR) / "tests/review-report";
    fs::remove_all(out);
    const fs::path project = fs::path(FACEMAP_RESOURCES) / "pipelines/candide3-to-waters.fmproj";
    ASSERT_EQ(facemap("report " + project.string() + " -o " + out.string(), out.string() + ".log"),
              0)
        << readText(out.string() + ".log");

    const fm::fec::MappingTable table = fm::fec::loadMappingTable(out / "mapping.json");
    ASSERT_EQ(table.regions.size(), 4u);
    EXPECT_TRUE(fs::exists(out / "mapping.csv"));
    const std::string html = readText(out / "report.html");
    int pairs = 0;
    for (const fm::fec::RegionMapping& region : table.regions) {
        int mapped = 0;
        for (const fm::fec::MappingPair& pair : region.forward) {
            mapped += pair.target ? 1 : 0;
        }
        EXPECT_EQ(mapped, region.parts.m1 - region.parts.failedForward);
        for (int k = 1; k <= mapped; ++k) {
            char file[64];
            std::snprintf(file, sizeof file, "pairs/%s-%03d.png", region.region.c_str(), k);
            EXPECT_TRUE(fs::exists(out / file)) << file;
            EXPECT_NE(html.find(std::string("<img src=\"") + file + "\""), std::string::npos)
                << file;
        }
        char next[64];
        std::snprintf(next, sizeof next, "pairs/%s-%03d.png", region.region.c_str(), mapped + 1);
        EXPECT_FALSE(fs::exists(out / next)) << next;
        pairs += mapped;
    }
    EXPECT_NE(readText(out.string() + ".log").find(std::to_string(pairs) + " pair images"),
              std::string::npos);
    // Source above target, each cell 260 x 230.
    const fm::render::Image first = fm::render::readPng(out / "pairs/mouth-001.png");
    EXPECT_EQ(first.width, 260);
    EXPECT_EQ(first.height, 460);
    EXPECT_TRUE(fs::exists(out / "fitness-parts.png"));
    EXPECT_TRUE(fs::exists(out / "training.png"));
    EXPECT_NE(html.find("<img src=\"training.png\""), std::string::npos);
    EXPECT_NE(html.find("<td>left_eyebrow</td>"), std::string::npos);
}

TEST(ReportCli, AProjectWithoutReviewNodeIsAnError) {
    const fs::path out = fs::path(FACEMAP_BINARY_DIR) / "tests/review-report-bad";
    const fs::path project = fs::path(FACEMAP_TEST_DATA) / "pipelines/unknown-kind.fmproj";
    EXPECT_EQ(facemap("report " + project.string() + " -o " + out.string(), out.string() + ".log"),
              1);
    EXPECT_NE(readText(out.string() + ".log").find("unknown-kind.fmproj"), std::string::npos);
}

}  // namespace
