// facemap report PROJECT.fmproj -o OUT_DIR: runs a pipeline file headless like `facemap run`,
// then writes the review export of its Review node: the reviewed mapping table (JSON, CSV),
// an image of every mapping pair, the fitness charts and report.html. GUI builds only (the
// images need VTK and QCustomPlot, which need no display).

#include <filesystem>
#include <iostream>
#include <mutex>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/pipeline/project.hpp"
#include "facemap/review/report_images.hpp"

namespace fm::cli {

void addReportCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "report", "Run a pipeline file and write its review as report.html, tables and images");
    struct Options {
        std::string project;
        std::string output;
        std::string name = "mapping";
        std::string compare;
    };
    auto options = std::make_shared<Options>();
    command->add_option("PROJECT", options->project, "The .fmproj file (needs a Review node)")
        ->required();
    command->add_option("-o,--output", options->output, "Folder to write into")->required();
    command->add_option("--name", options->name, "Base name of the table files")
        ->capture_default_str();
    command->add_option("--compare", options->compare,
                        "Another run's mapping table (or its output folder, holding "
                        "mapping.json): adds a side-by-side section");
    command->callback([&context, options] {
        context.run([&] {
            std::shared_ptr<const PluginManager> plugins(&context.plugins(),
                                                         [](const PluginManager*) {});
            const pipeline::NodeRegistry registry = pipeline::standardNodeRegistry(plugins);
            pipeline::Graph graph(registry);
            pipeline::loadProject(options->project, graph);
            const pipeline::NodeId review = review::findNodeOfKind(graph, "review");
            if (review == 0) {
                throw Error::inFile(options->project, "the pipeline has no Review node");
            }
            review::ExportOptions exportOptions;
            exportOptions.name = options->name;
            if (!options->compare.empty()) {
                const std::filesystem::path other = review::comparisonTableFile(options->compare);
                exportOptions.compareWith = fec::loadMappingTable(other);
                exportOptions.compareCaption = other.string();
            }
            pipeline::Evaluator evaluator(graph);
            std::mutex events;
            review::TrainingCurves curves;
            pipeline::RunOptions run;
            run.outputDirectory = options->output;
            run.onEvent = [&](pipeline::NodeId, const std::string& topic,
                              const nlohmann::json& data) {
                if (topic == "training") {
                    std::lock_guard lock(events);
                    review::addTrainingEvent(curves, data);
                }
            };
            if (!evaluator.run({review}, run)) {
                throw Error::inFile(options->project,
                                    "the pipeline did not reach its Review node: " +
                                        evaluator.status(review).message);
            }
            const review::ReviewSources sources =
                review::collectReviewSources(graph, evaluator, review);
            const review::ExportSummary summary =
                review::writeReviewExport(sources, curves, options->output, exportOptions);
            std::cout << "wrote " << summary.report.string() << ": "
                      << sources.mapping().table.regions.size() << " regions, "
                      << summary.pairImages << " pair images, " << summary.charts << " charts";
            if (exportOptions.compareWith) {
                int rows = 0;
                int differing = 0;
                for (const review::RegionPairComparison& region :
                     review::comparePairs(sources.mapping().table, *exportOptions.compareWith)) {
                    rows += static_cast<int>(region.rows.size());
                    differing += region.differing();
                }
                std::cout << ", side by side with " << exportOptions.compareCaption << ": "
                          << differing << " of " << rows << " rows differ";
            }
            std::cout << "\n";
        });
    });
}

}  // namespace fm::cli
