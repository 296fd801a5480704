#pragma once
// The export report as one HTML page (plain HTML + inline CSS, no scripts): faces and options,
// per region the fitness parts, the pair images, the mapped pairs and the failures, the
// combined lookup table with overrides marked, and the fitness charts. Images are files
// beside the page, named relative to it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "facemap/fec/mapping_table.hpp"
#include "facemap/review/review_data.hpp"

namespace fm::review {

struct ReportImage {
    std::string file;  // relative to the report
    std::string caption;
};

struct ReportRegionImages {
    std::string region;
    std::vector<ReportImage> images;
};

// A second run beside this one: per region the numbers and the pair rows, differing rows
// marked, each row with an image (source | this run's target | the other's) when drawn.
struct ReportComparison {
    std::string caption;  // where the other run came from
    std::vector<RegionPairComparison> regions;
    std::vector<std::vector<std::string>> rowImages;  // per region, per row; may be empty
};

struct ReportContent {
    std::string title = "FaceMap mapping report";
    std::string parametersOrigin;        // "constrained PSO, 3 x 10 ...", "manual defaults"
    std::vector<std::string> overrides;  // as the Review node lists them
    std::vector<ReportImage> charts;
    std::vector<ReportRegionImages> regionImages;
    std::vector<std::string> files;  // other files written beside it (mapping.json, .csv)
    std::optional<ReportComparison> comparison;
    std::string note;  // shown under the title, e.g. why there are no pair images
};

// Escapes & < > " ' for text and attribute values.
[[nodiscard]] std::string escapeHtml(const std::string& text);
[[nodiscard]] std::string htmlReport(const fec::MappingTable& table, const ReportContent& content);
// Written atomically; throws fm::Error naming the file.
void writeHtmlReport(const std::filesystem::path& path, const fec::MappingTable& table,
                     const ReportContent& content);

}  // namespace fm::review
