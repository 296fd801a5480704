#pragma once
// The pictures of a review and the whole export in one go (GUI builds: VTK offscreen renders
// and QCustomPlot charts, both without a display). Plain C++ interface.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "facemap/render/image.hpp"
#include "facemap/review/review_data.hpp"

namespace fm::render {
class OffscreenRenderer;
}

namespace fm::review {

// One mapping pair as in Appendix 2: the source expression above, the target below, each
// captioned with its face and parameters. Needs the faces and expression sets of `sources`;
// throws fm::Error if they are missing or an expression index is out of range.
[[nodiscard]] render::Image renderPair(render::OffscreenRenderer& renderer,
                                       const ReviewSources& sources, const fec::MappingPair& pair,
                                       bool restored, int cellWidth = 260, int cellHeight = 230);

// One row of two runs side by side: the source expression, this run's target and the other
// run's (a failed or unlisted target: the neutral target face captioned so). The other run's
// targets are drawn from this run's target expression set, matched by label.
[[nodiscard]] render::Image renderComparisonRow(render::OffscreenRenderer& renderer,
                                                const ReviewSources& sources,
                                                const PairComparisonRow& row,
                                                const std::string& otherCaption,
                                                int cellWidth = 240, int cellHeight = 220,
                                                bool captions = true);

// Runs a job where Qt widgets may be made (the charts are QCustomPlot widgets): the GUI
// thread of a studio, the calling thread of the CLI. Empty: the calling thread. While it
// waits it asks `progress`; false there means cancelled (throw fm::Cancelled, and the job
// must then never run).
using WidgetThreadRunner =
    std::function<void(const std::function<void()>& job, const ProgressCallback& progress)>;

struct ExportOptions {
    std::string name = "mapping";
    bool tables = true;  // NAME.json and NAME.csv (the Export node writes its own)
    bool csv = true;
    std::optional<fec::MappingTable> compareWith;  // a second run: the side-by-side section
    std::string compareCaption;
    ProgressCallback progress;  // per image; false: throws fm::Cancelled
    WidgetThreadRunner charts;
};

struct ExportSummary {
    std::filesystem::path report;  // report.html
    int pairImages = 0;
    int comparisonImages = 0;
    int charts = 0;
    std::vector<std::filesystem::path> files;  // everything written
};

// Writes into `folder`: NAME.json and NAME.csv (the reviewed table), pairs/REGION-NN.png for
// every mapped pair, fitness-parts.png and, when trained, training.png, and report.html.
[[nodiscard]] ExportSummary writeReviewExport(const ReviewSources& sources,
                                              const TrainingCurves& curves,
                                              const std::filesystem::path& folder,
                                              const std::string& name = "mapping");
// With a second run: also compare/REGION-NNN.png per row and the side-by-side section.
[[nodiscard]] ExportSummary writeReviewExport(const ReviewSources& sources,
                                              const TrainingCurves& curves,
                                              const std::filesystem::path& folder,
                                              const ExportOptions& options);

// Registers the Export node's report writer with the pipeline (pipeline/export_report.hpp):
// from then on every Export node with Report on writes report.html, the charts and the pair
// images beside its tables, its training curves from the PSO node's output.
void installExportReport(WidgetThreadRunner charts = {});

}  // namespace fm::review
