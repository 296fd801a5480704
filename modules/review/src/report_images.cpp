#include "facemap/review/report_images.hpp"

#include <cstdio>
#include <memory>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/render/face_scene.hpp"
#include "facemap/render/offscreen.hpp"
#include "facemap/report/plots.hpp"
#include "facemap/review/html_report.hpp"

namespace fm::review {
namespace {

std::unique_ptr<render::FaceScene> expressionScene(const FaceModel& face, const ExpressionSet& set,
                                                   const RegionSet* regions,
                                                   const fec::ExpressionRef& expression,
                                                   const std::string& caption) {
    if (expression.expression < 0 || expression.expression >= set.size()) {
        throw Error::atField("review", "expression",
                             "expression " + std::to_string(expression.expression) +
                                 " is not in the expression set of " + set.faceName);
    }
    auto scene = std::make_unique<render::FaceScene>();
    scene->setMesh(face.neutral);
    scene->setPositions(set.expressions[static_cast<std::size_t>(expression.expression)].positions);
    if (regions != nullptr && regions->vertexCount == face.vertexCount()) {
        scene->setRegionColours(*regions);
    }
    scene->setCaption(caption, 13);
    return scene;
}

std::string safeName(const std::string& text) {
    std::string out;
    for (char c : text) {
        out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    }
    return out;
}

}  // namespace

render::Image renderPair(render::OffscreenRenderer& renderer, const ReviewSources& sources,
                         const fec::MappingPair& pair, bool restored, int cellWidth,
                         int cellHeight) {
    const FaceModel* sourceFace = sources.sourceModel();
    const FaceModel* targetFace = sources.targetModel();
    const ExpressionSet* sourceSet = sources.sourceExpressions();
    const ExpressionSet* targetSet = sources.targetExpressions();
    if (!sourceFace || !targetFace || !sourceSet || !targetSet || !pair.target) {
        throw Error::inFile("review",
                            "a pair image needs both faces, both expression sets "
                            "and a mapped pair");
    }
    auto top = expressionScene(*sourceFace, *sourceSet, sources.sourceRegions(), pair.source,
                               describeExpression(pair.source) + (restored ? "  (restored)" : ""));
    auto bottom = expressionScene(*targetFace, *targetSet, sources.targetRegions(), *pair.target,
                                  describeExpression(*pair.target));
    return renderer.renderGrid({top.get(), bottom.get()}, 1, cellWidth, cellHeight);
}

ExportSummary writeReviewExport(const ReviewSources& sources, const TrainingCurves& curves,
                                const std::filesystem::path& folder, const std::string& name) {
    const fec::MappingTable& table = sources.mapping().table;
    ExportSummary summary;
    std::filesystem::create_directories(folder / "pairs");
    ReportContent content;
    content.overrides = sources.mapping().overrides;

    fec::saveMappingTable(folder / (name + ".json"), table);
    fec::saveMappingTableCsv(folder / (name + ".csv"), table);
    content.files = {name + ".json", name + ".csv"};
    summary.files = {folder / (name + ".json"), folder / (name + ".csv")};

    // Fitness parts of every region, always available.
    report::Figure parts;
    parts.title = table.sourceFace + " -> " + table.targetFace + ": fitness parts per region";
    report::Panel panel;
    panel.xLabel = "region (1.." + std::to_string(table.regions.size()) + ", in table order)";
    panel.yLabel = "value";
    const char* partNames[] = {"fit_map", "fit_restored", "fit_lost", "fitness"};
    for (int part = 0; part < 4; ++part) {
        report::Bars bars;
        bars.name = partNames[part];
        bars.width = 0.18;
        for (std::size_t r = 0; r < table.regions.size(); ++r) {
            const fec::FitnessParts& p = table.regions[r].parts;
            const double values[] = {p.fitMap, p.fitRestored, p.fitLost, p.fitness};
            bars.centres.push_back(static_cast<double>(r + 1) + (part - 1.5) * 0.2);
            bars.heights.push_back(values[part]);
        }
        panel.bars.push_back(bars);
    }
    panel.yMin = 0.0;
    parts.panels.push_back(panel);
    report::savePng(parts, folder / "fitness-parts.png");
    content.charts.push_back({"fitness-parts.png", "Fitness parts per region: " + [&] {
                                  std::string list;
                                  for (std::size_t r = 0; r < table.regions.size(); ++r) {
                                      list += (r ? ", " : "") + std::to_string(r + 1) + " " +
                                              table.regions[r].region;
                                  }
                                  return list;
                              }()});
    summary.files.push_back(folder / "fitness-parts.png");
    ++summary.charts;

    if (!curves.empty()) {
        report::Figure training;
        training.title = "PSO training: best and median swarm fitness per iteration";
        training.columns = curves.size() > 1 ? 2 : 1;
        training.height = 330 * static_cast<int>((curves.size() + 1) / 2);
        for (const auto& [region, curve] : curves) {
            report::Panel p;
            p.title = region;
            p.xLabel = "iteration";
            p.yLabel = "fitness";
            p.series.push_back({"best", curve.iterations, curve.best, report::SeriesStyle::Steps});
            p.series.push_back({"median of swarms", curve.iterations, curve.median});
            training.panels.push_back(p);
        }
        report::savePng(training, folder / "training.png");
        content.charts.push_back({"training.png", "Training curves"});
        summary.files.push_back(folder / "training.png");
        ++summary.charts;
    }

    render::OffscreenRenderer renderer;
    for (const RegionPairs& pairs : regionPairs(table)) {
        ReportRegionImages images{pairs.region, {}};
        for (std::size_t k = 0; k < pairs.mapped.size(); ++k) {
            char index[32];
            std::snprintf(index, sizeof index, "%03zu", k + 1);
            const std::string file = "pairs/" + safeName(pairs.region) + "-" + index + ".png";
            render::writePng(renderPair(renderer, sources, pairs.mapped[k], pairs.restored[k]),
                             folder / file);
            images.images.push_back({file, pairs.mapped[k].source.label + " -> " +
                                               describeExpression(*pairs.mapped[k].target)});
            summary.files.push_back(folder / file);
            ++summary.pairImages;
        }
        content.regionImages.push_back(std::move(images));
    }

    content.title = "FaceMap report: " + table.sourceFace + " -> " + table.targetFace;
    summary.report = folder / "report.html";
    writeHtmlReport(summary.report, table, content);
    summary.files.push_back(summary.report);
    return summary;
}

}  // namespace fm::review
