// facemap report on the shipped example: report.html, the reviewed tables and one image per
// mapped pair, checked against the table the command wrote.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "facemap/core/progress.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/pipeline/project.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/render/image.hpp"
#include "facemap/review/report_images.hpp"
#include "facemap/review/review_data.hpp"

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

// Every <img src> of a page: files that exist beside it and read as PNG images.
int checkImages(const fs::path& page) {
    const std::string html = readText(page);
    const std::regex image("<img src=\"([^\"]+)\"");
    int count = 0;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), image);
         it != std::sregex_iterator(); ++it) {
        const fs::path file = page.parent_path() / (*it)[1].str();
        EXPECT_TRUE(fs::exists(file)) << file;
        if (fs::exists(file)) {
            const fm::render::Image png = fm::render::readPng(file);
            EXPECT_GT(png.width, 0) << file;
        }
        ++count;
    }
    return count;
}

// A small pipeline (jaw and left eyebrow, 2 swarms x 4 particles x 4 iterations) with
// another PSO seed, written beside the test's output.
fs::path smallProject(const fs::path& folder, int seed) {
    nlohmann::json project = nlohmann::json::parse(
        readText(fs::path(FACEMAP_TEST_DATA) / "pipelines/small-report.fmproj"));
    for (nlohmann::json& node : project.at("nodes")) {
        if (node.at("kind") == "pso-training") {
            node["settings"]["seed"] = seed;
        }
    }
    fs::create_directories(folder);
    const fs::path file = folder / ("small-seed" + std::to_string(seed) + ".fmproj");
    std::ofstream(file) << project.dump(1);
    return file;
}

// `facemap run`: the Export node itself writes the report, its charts and every pair image.
TEST(RunCli, TheExportNodeWritesTheReportAndItsImages) {
    const fs::path out = fs::path(FACEMAP_BINARY_DIR) / "tests/review-run-export";
    fs::remove_all(out);
    const fs::path project = fs::path(FACEMAP_TEST_DATA) / "pipelines/small-report.fmproj";
    ASSERT_EQ(facemap("run " + project.string() + " -o " + out.string(), out.string() + ".log"), 0)
        << readText(out.string() + ".log");
    ASSERT_TRUE(fs::exists(out / "report.html")) << readText(out.string() + ".log");
    const fm::fec::MappingTable table = fm::fec::loadMappingTable(out / "mapping.json");
    ASSERT_EQ(table.regions.size(), 2u);
    int mapped = 0;
    for (const fm::fec::RegionMapping& region : table.regions) {
        mapped += region.parts.m1 - region.parts.failedForward;
    }
    ASSERT_GT(mapped, 0);
    // The pair images, the parts chart and the training chart (the PSO node's history).
    EXPECT_EQ(checkImages(out / "report.html"), mapped + 2);
    EXPECT_TRUE(fs::exists(out / "training.png"));
    EXPECT_TRUE(fs::exists(out / "pairs/jaw-001.png"));
    EXPECT_NE(readText(out.string() + ".log").find("report.html"), std::string::npos);

    // Report off: the tables only.
    nlohmann::json off = nlohmann::json::parse(readText(project));
    for (nlohmann::json& node : off.at("nodes")) {
        if (node.at("kind") == "export") {
            node["settings"]["report"] = false;
        }
    }
    const fs::path quiet = out.string() + "-off";
    fs::remove_all(quiet);
    fs::create_directories(quiet);
    std::ofstream(quiet / "off.fmproj") << off.dump(1);
    ASSERT_EQ(facemap("run " + (quiet / "off.fmproj").string() + " -o " + (quiet / "out").string(),
                      quiet.string() + ".log"),
              0);
    EXPECT_TRUE(fs::exists(quiet / "out/mapping.json"));
    EXPECT_FALSE(fs::exists(quiet / "out/report.html"));
}

// The export reports its progress per image, in order, to 1; a false answer stops it with
// fm::Cancelled before the page is written.
TEST(ReviewExport, ProgressRisesToOneAndCancelStopsIt) {
    auto plugins = std::make_shared<fm::PluginManager>();
    plugins->loadDefaults();
    const fm::pipeline::NodeRegistry registry = fm::pipeline::standardNodeRegistry(plugins);
    fm::pipeline::Graph graph(registry);
    fm::pipeline::loadProject(fs::path(FACEMAP_TEST_DATA) / "pipelines/small-report.fmproj", graph);
    const fm::pipeline::NodeId review = fm::review::findNodeOfKind(graph, "review");
    fm::pipeline::Evaluator evaluator(graph);
    ASSERT_TRUE(evaluator.run({review}));
    const fm::review::ReviewSources sources =
        fm::review::collectReviewSources(graph, evaluator, review);
    ASSERT_TRUE(sources.ready());

    const fs::path out = fs::path(FACEMAP_BINARY_DIR) / "tests/review-export-progress";
    fs::remove_all(out);
    std::vector<double> fractions;
    fm::review::ExportOptions options;
    options.progress = [&](double fraction, std::string_view) {
        fractions.push_back(fraction);
        return true;
    };
    const fm::review::ExportSummary summary =
        fm::review::writeReviewExport(sources, fm::review::trainingCurvesOf(sources), out, options);
    ASSERT_GE(fractions.size(), static_cast<std::size_t>(summary.pairImages + 2));
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
    EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
    EXPECT_EQ(summary.charts, 2);  // the PSO node's history gives the training chart

    const fs::path stopped = out.string() + "-cancelled";
    fs::remove_all(stopped);
    int calls = 0;
    options.progress = [&](double, std::string_view) { return ++calls < 5; };
    EXPECT_THROW((void)fm::review::writeReviewExport(sources, {}, stopped, options), fm::Cancelled);
    EXPECT_FALSE(fs::exists(stopped / "report.html"));
    int written = 0;
    for (const auto& entry : fs::directory_iterator(stopped / "pairs")) {
        written += entry.path().extension() == ".png" ? 1 : 0;
    }
    EXPECT_EQ(written, 3);  // calls 2, 3 and 4 came before images 1, 2 and 3
}

// Without the faces upstream (a table alone) the export still writes the tables, the charts
// and the page, which says why it has no pair images.
TEST(ReviewExport, WithoutFacesTheReportSaysWhyThereAreNoPairImages) {
    const fs::path out = fs::path(FACEMAP_BINARY_DIR) / "tests/review-export-no-faces";
    fs::remove_all(out);
    fm::pipeline::MappingResult reviewed;
    reviewed.table.sourceFace = "src";
    reviewed.table.targetFace = "tgt";
    fm::fec::RegionMapping jaw;
    jaw.region = "jaw";
    jaw.parts.fitness = 1.5;
    fm::fec::MappingPair pair;
    pair.source.label = "open@1";
    pair.target = fm::fec::ExpressionRef{0, "drop@1", "drop", 1.0, {{"drop", 1.0}}};
    jaw.forward = {pair};
    reviewed.table.regions = {jaw};
    fm::review::ReviewSources sources;
    sources.result = fm::pipeline::PortValue::make(fm::pipeline::PortType::Review, reviewed);
    const fm::review::ExportSummary summary = fm::review::writeReviewExport(sources, {}, out);
    EXPECT_EQ(summary.pairImages, 0);
    EXPECT_EQ(summary.charts, 1);  // fitness parts; no training history given
    EXPECT_TRUE(fs::exists(out / "mapping.csv"));
    EXPECT_NE(readText(out / "report.html").find("No pair images"), std::string::npos);
    EXPECT_EQ(checkImages(out / "report.html"), 1);
}

// `facemap report --compare`: two trainings (seeds 1 and 2) side by side in report.html.
TEST(ReportCli, CompareAddsTheSideBySideSection) {
    const fs::path out = fs::path(FACEMAP_BINARY_DIR) / "tests/review-report-compare";
    fs::remove_all(out);
    const fs::path first = smallProject(out, 1);
    const fs::path second = smallProject(out, 2);
    ASSERT_EQ(facemap("report " + second.string() + " -o " + (out / "seed2").string(),
                      out.string() + "-2.log"),
              0)
        << readText(out.string() + "-2.log");
    // The other run given as its output folder.
    ASSERT_EQ(facemap("report " + first.string() + " -o " + (out / "seed1").string() +
                          " --compare " + (out / "seed2").string(),
                      out.string() + "-1.log"),
              0)
        << readText(out.string() + "-1.log");
    const fm::fec::MappingTable one = fm::fec::loadMappingTable(out / "seed1/mapping.json");
    const fm::fec::MappingTable two = fm::fec::loadMappingTable(out / "seed2/mapping.json");
    int rows = 0;
    int differing = 0;
    const auto regions = fm::review::comparePairs(one, two);
    for (const fm::review::RegionPairComparison& region : regions) {
        rows += static_cast<int>(region.rows.size());
        differing += region.differing();
    }
    ASSERT_EQ(regions.size(), 2u);
    const std::string log = readText(out.string() + "-1.log");
    EXPECT_NE(log.find(std::to_string(differing) + " of " + std::to_string(rows) + " rows differ"),
              std::string::npos)
        << log;
    const std::string html = readText(out / "seed1/report.html");
    EXPECT_NE(html.find("Side by side with"), std::string::npos);
    std::size_t marked = 0;
    for (std::size_t at = html.find("<tr class=\"differs\">"); at != std::string::npos;
         at = html.find("<tr class=\"differs\">", at + 1)) {
        ++marked;
    }
    EXPECT_EQ(marked, static_cast<std::size_t>(differing));
    for (int k = 1; k <= static_cast<int>(regions[0].rows.size()); ++k) {
        char file[64];
        std::snprintf(file, sizeof file, "compare/jaw-%03d.png", k);
        EXPECT_TRUE(fs::exists(out / "seed1" / file)) << file;
    }
    // A second run that is not there: exit 1 naming it, before anything runs.
    const fs::path missing = out / "no-such-run";
    EXPECT_EQ(facemap("report " + first.string() + " -o " + (out / "bad").string() + " --compare " +
                          missing.string(),
                      out.string() + "-bad.log"),
              1);
    EXPECT_NE(readText(out.string() + "-bad.log").find(missing.string()), std::string::npos);
    EXPECT_FALSE(fs::exists(out / "bad/report.html"));

    // A row image: source | this run | other run, 240 px cells.
    EXPECT_EQ(fm::render::readPng(out / "seed1/compare/jaw-001.png").width, 720);
    checkImages(out / "seed1/report.html");
}

}  // namespace
