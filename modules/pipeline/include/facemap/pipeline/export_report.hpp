#pragma once
// The Export node's report (report.html, charts, a PNG of every pair) needs a renderer, which
// the pipeline may not depend on. The program that runs pipelines (the CLI, the studio)
// registers a writer here; the Export node calls it after writing the tables. Without one the
// node writes the tables only and says so in its log.

#include <filesystem>
#include <functional>
#include <string>

#include "facemap/core/progress.hpp"
#include "facemap/pipeline/graph.hpp"
#include "facemap/pipeline/mapping_values.hpp"

namespace fm::pipeline {

struct ExportReportRequest {
    const MappingResult& reviewed;  // the Export node's input
    std::filesystem::path folder;   // where the tables went
    std::string name;               // their base name ("mapping")
    int exportNode = 0;
    const PipelineView* upstream = nullptr;  // the faces and expressions the mapping came from
    ProgressCallback progress;               // false: cancelled (throw fm::Cancelled)
    std::function<void(const std::string&)> log;
};
// Returns the page it wrote. Throws fm::Error (or fm::Cancelled).
using ExportReportWriter = std::function<std::filesystem::path(const ExportReportRequest&)>;

// Process-wide; an empty writer removes it. Thread-safe.
void setExportReportWriter(ExportReportWriter writer);
[[nodiscard]] ExportReportWriter exportReportWriter();

}  // namespace fm::pipeline
