#include "facemap/review/report_images.hpp"

#include <cctype>
#include <cstdio>
#include <exception>
#include <memory>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/pipeline/export_report.hpp"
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

// The neutral face with a caption only, for a target that failed or is not in the set.
std::unique_ptr<render::FaceScene> captionScene(const FaceModel& face, const RegionSet* regions,
                                                const std::string& caption) {
    auto scene = std::make_unique<render::FaceScene>();
    scene->setMesh(face.neutral);
    if (regions != nullptr && regions->vertexCount == face.vertexCount()) {
        scene->setRegionColours(*regions);
    }
    scene->setCaption(caption, 13);
    return scene;
}

void checkProgress(const ProgressCallback& progress, double fraction, const std::string& what) {
    if (progress && !progress(fraction, what)) {
        throw Cancelled{};
    }
}

// fitness-parts.png (always) and training.png (when trained), listed in the report.
void writeCharts(const fec::MappingTable& table, const TrainingCurves& curves,
                 const std::filesystem::path& folder, ReportContent& content,
                 ExportSummary& summary) {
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
    std::string list;
    for (std::size_t r = 0; r < table.regions.size(); ++r) {
        list += (r ? ", " : "") + std::to_string(r + 1) + " " + table.regions[r].region;
    }
    content.charts.push_back({"fitness-parts.png", "Fitness parts per region: " + list});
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
}

}  // namespace

render::Image renderComparisonRow(render::OffscreenRenderer& renderer, const ReviewSources& sources,
                                  const PairComparisonRow& row, const std::string& otherCaption,
                                  int cellWidth, int cellHeight, bool captions) {
    const FaceModel* sourceFace = sources.sourceModel();
    const FaceModel* targetFace = sources.targetModel();
    const ExpressionSet* sourceSet = sources.sourceExpressions();
    const ExpressionSet* targetSet = sources.targetExpressions();
    if (!sourceFace || !targetFace || !sourceSet || !targetSet) {
        throw Error::inFile("review", "a comparison image needs both faces and expression sets");
    }
    auto source = expressionScene(*sourceFace, *sourceSet, sources.sourceRegions(), row.source,
                                  "source\n" + describeExpression(row.source));
    const auto targetScene = [&](bool listed, const std::optional<fec::ExpressionRef>& target,
                                 const std::string& run) {
        if (!listed) {
            return captionScene(*targetFace, sources.targetRegions(), run + "\nnot in this run");
        }
        if (!target) {
            return captionScene(*targetFace, sources.targetRegions(), run + "\nfailed");
        }
        const int index = target->expression;
        if (index < 0 || index >= targetSet->size() || targetSet->label(index) != target->label) {
            return captionScene(*targetFace, sources.targetRegions(),
                                run + "\n" + target->label + " (not in this set)");
        }
        return expressionScene(*targetFace, *targetSet, sources.targetRegions(), *target,
                               run + "\n" + describeExpression(*target));
    };
    auto first = targetScene(row.inFirst, row.first, "this run");
    auto second = targetScene(row.inSecond, row.second, otherCaption);
    if (!captions) {
        for (render::FaceScene* scene : {source.get(), first.get(), second.get()}) {
            scene->setCaption("", 13);
        }
    }
    return renderer.renderGrid({source.get(), first.get(), second.get()}, 3, cellWidth, cellHeight);
}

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
    ExportOptions options;
    options.name = name;
    return writeReviewExport(sources, curves, folder, options);
}

ExportSummary writeReviewExport(const ReviewSources& sources, const TrainingCurves& curves,
                                const std::filesystem::path& folder, const ExportOptions& options) {
    const fec::MappingTable& table = sources.mapping().table;
    const std::string& name = options.name;
    ExportSummary summary;
    std::filesystem::create_directories(folder / "pairs");
    ReportContent content;
    content.overrides = sources.mapping().overrides;

    if (options.tables) {
        fec::saveMappingTable(folder / (name + ".json"), table);
        summary.files.push_back(folder / (name + ".json"));
        if (options.csv) {
            fec::saveMappingTableCsv(folder / (name + ".csv"), table);
            summary.files.push_back(folder / (name + ".csv"));
        }
    }
    content.files = {name + ".json"};
    if (options.csv) {
        content.files.push_back(name + ".csv");
    }

    // Work units for progress: every pair and comparison image, and the charts.
    const std::vector<RegionPairs> allPairs = regionPairs(table);
    std::vector<RegionPairComparison> comparison;
    if (options.compareWith) {
        comparison = comparePairs(table, *options.compareWith);
    }
    double total = 2.0;
    for (const RegionPairs& pairs : allPairs) {
        total += static_cast<double>(pairs.mapped.size());
    }
    for (const RegionPairComparison& region : comparison) {
        total += static_cast<double>(region.rows.size());
    }
    double done = 0.0;
    checkProgress(options.progress, 0.0, "charts");

    // The charts are widgets: drawn where the caller says widgets may be made.
    std::exception_ptr chartError;
    const std::function<void()> drawCharts = [&] {
        try {
            writeCharts(table, curves, folder, content, summary);
        } catch (...) {
            chartError = std::current_exception();
        }
    };
    if (options.charts) {
        options.charts(drawCharts, options.progress);
    } else {
        drawCharts();
    }
    if (chartError) {
        std::rethrow_exception(chartError);
    }
    done += 2.0;

    // A pipeline whose faces are not at hand (none upstream) still gets its tables and charts.
    const bool canDraw = sources.sourceModel() && sources.targetModel() &&
                         sources.sourceExpressions() && sources.targetExpressions();
    if (!canDraw) {
        content.note = "No pair images: the faces the mapping came from are not in the pipeline.";
    }
    render::OffscreenRenderer renderer;
    for (const RegionPairs& pairs : canDraw ? allPairs : std::vector<RegionPairs>{}) {
        ReportRegionImages images{pairs.region, {}};
        for (std::size_t k = 0; k < pairs.mapped.size(); ++k) {
            checkProgress(options.progress, done / total, pairs.region);
            char index[32];
            std::snprintf(index, sizeof index, "%03zu", k + 1);
            const std::string file = "pairs/" + safeName(pairs.region) + "-" + index + ".png";
            render::writePng(renderPair(renderer, sources, pairs.mapped[k], pairs.restored[k]),
                             folder / file);
            images.images.push_back({file, pairs.mapped[k].source.label + " -> " +
                                               describeExpression(*pairs.mapped[k].target)});
            summary.files.push_back(folder / file);
            ++summary.pairImages;
            done += 1.0;
        }
        content.regionImages.push_back(std::move(images));
    }

    if (options.compareWith && !canDraw) {
        ReportComparison section;
        section.caption = options.compareCaption.empty() ? "the other run" : options.compareCaption;
        section.regions = std::move(comparison);
        content.comparison = std::move(section);
    } else if (options.compareWith) {
        ReportComparison section;
        section.caption = options.compareCaption.empty() ? "the other run" : options.compareCaption;
        std::filesystem::create_directories(folder / "compare");
        for (const RegionPairComparison& region : comparison) {
            std::vector<std::string> files;
            for (std::size_t k = 0; k < region.rows.size(); ++k) {
                checkProgress(options.progress, done / total, region.region);
                char index[32];
                std::snprintf(index, sizeof index, "%03zu", k + 1);
                const std::string file =
                    "compare/" + safeName(region.region) + "-" + index + ".png";
                render::writePng(
                    renderComparisonRow(renderer, sources, region.rows[k], "other run"),
                    folder / file);
                files.push_back(file);
                summary.files.push_back(folder / file);
                ++summary.comparisonImages;
                done += 1.0;
            }
            section.rowImages.push_back(std::move(files));
        }
        section.regions = std::move(comparison);
        content.comparison = std::move(section);
    }

    content.title = "FaceMap report: " + table.sourceFace + " -> " + table.targetFace;
    summary.report = folder / "report.html";
    writeHtmlReport(summary.report, table, content);
    summary.files.push_back(summary.report);
    checkProgress(options.progress, 1.0, "report.html");
    return summary;
}

void installExportReport(WidgetThreadRunner charts) {
    pipeline::setExportReportWriter([charts = std::move(charts)](
                                        const pipeline::ExportReportRequest& request) {
        if (request.upstream == nullptr) {
            throw Error::inFile("export", "the report needs the pipeline the mapping came from");
        }
        const auto input = request.upstream->inputConnection(request.exportNode, 0);
        if (!input) {
            throw Error::inFile("export", "the Export node's input is not connected");
        }
        const ReviewSources sources = collectReviewSources(*request.upstream, input->fromNode);
        if (!sources.ready()) {
            throw Error::inFile("export", "the Review node has no result");
        }
        ExportOptions options;
        options.name = request.name;
        options.tables = false;
        options.progress = request.progress;
        options.charts = charts;
        const ExportSummary summary =
            writeReviewExport(sources, trainingCurvesOf(sources), request.folder, options);
        if (request.log) {
            request.log(std::to_string(summary.pairImages) + " pair images, " +
                        std::to_string(summary.charts) + " charts in " + request.folder.string());
        }
        return summary.report;
    });
}

}  // namespace fm::review
