#pragma once
// The pictures of a review and the whole export in one go (GUI builds: VTK offscreen renders
// and QCustomPlot charts, both without a display). Plain C++ interface.

#include <filesystem>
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

struct ExportSummary {
    std::filesystem::path report;  // report.html
    int pairImages = 0;
    int charts = 0;
    std::vector<std::filesystem::path> files;  // everything written
};

// Writes into `folder`: NAME.json and NAME.csv (the reviewed table), pairs/REGION-NN.png for
// every mapped pair, fitness-parts.png and, when trained, training.png, and report.html.
[[nodiscard]] ExportSummary writeReviewExport(const ReviewSources& sources,
                                              const TrainingCurves& curves,
                                              const std::filesystem::path& folder,
                                              const std::string& name = "mapping");

}  // namespace fm::review
