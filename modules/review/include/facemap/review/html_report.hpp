#pragma once
// The export report as one HTML page (plain HTML + inline CSS, no scripts): faces and options,
// per region the fitness parts, the pair images, the mapped pairs and the failures, the
// combined lookup table with overrides marked, and the fitness charts. Images are files
// beside the page, named relative to it.

#include <filesystem>
#include <string>
#include <vector>

#include "facemap/fec/mapping_table.hpp"

namespace fm::review {

struct ReportImage {
    std::string file;  // relative to the report
    std::string caption;
};

struct ReportRegionImages {
    std::string region;
    std::vector<ReportImage> images;
};

struct ReportContent {
    std::string title = "FaceMap mapping report";
    std::string parametersOrigin;        // "constrained PSO, 3 x 10 ...", "manual defaults"
    std::vector<std::string> overrides;  // as the Review node lists them
    std::vector<ReportImage> charts;
    std::vector<ReportRegionImages> regionImages;
    std::vector<std::string> files;  // other files written beside it (mapping.json, .csv)
};

// Escapes & < > " ' for text and attribute values.
[[nodiscard]] std::string escapeHtml(const std::string& text);
[[nodiscard]] std::string htmlReport(const fec::MappingTable& table, const ReportContent& content);
// Written atomically; throws fm::Error naming the file.
void writeHtmlReport(const std::filesystem::path& path, const fec::MappingTable& table,
                     const ReportContent& content);

}  // namespace fm::review
