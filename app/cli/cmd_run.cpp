// facemap run PROJECT.fmproj [-o OUT_DIR]: runs a studio pipeline file headless.

#include <iomanip>
#include <iostream>
#include <mutex>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/pipeline/project.hpp"

namespace fm::cli {

void addRunCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "run", "Run a pipeline file (.fmproj) as the studio would, without a display");
    struct Options {
        std::string project;
        std::string output = ".";
        bool quiet = false;
    };
    auto options = std::make_shared<Options>();
    command->add_option("PROJECT", options->project, "The .fmproj file")->required();
    command->add_option("-o,--output", options->output,
                        "Folder for what Export nodes write (default: the current folder)");
    command->add_flag("-q,--quiet", options->quiet, "Only errors and the summary");
    command->callback([&context, options] {
        context.run([&] {
            std::shared_ptr<const PluginManager> plugins(&context.plugins(),
                                                         [](const PluginManager*) {});
            const pipeline::NodeRegistry registry = pipeline::standardNodeRegistry(plugins);
            pipeline::Graph graph(registry);
            pipeline::loadProject(options->project, graph);
            pipeline::Evaluator evaluator(graph);
            std::mutex printing;
            pipeline::RunOptions run;
            run.outputDirectory = options->output;
            run.log = [&](const std::string& line) {
                if (!options->quiet) {
                    std::lock_guard lock(printing);
                    std::cerr << "  " << line << "\n";
                }
            };
            evaluator.setStatusObserver([&](pipeline::NodeId id, const pipeline::NodeStatus& s) {
                if (options->quiet || s.state == pipeline::NodeState::Running) {
                    return;
                }
                std::lock_guard lock(printing);
                std::cerr << "[" << graph.node(id)->title << "] " << pipeline::toString(s.state)
                          << (s.message.empty() ? "" : ": " + s.message) << "\n";
            });
            const bool ok = evaluator.run({}, run);
            int failed = 0;
            for (pipeline::NodeId id : graph.topologicalOrder()) {
                const pipeline::NodeStatus status = evaluator.status(id);
                if (status.state == pipeline::NodeState::Failed) {
                    ++failed;
                    std::cerr << "facemap: node '" << graph.node(id)->title
                              << "' failed: " << status.message << "\n";
                }
            }
            std::cout << (ok ? "pipeline finished: " : "pipeline stopped: ")
                      << graph.nodeIds().size() << " nodes, " << failed << " failed\n";
            if (!ok) {
                throw Error::inFile(options->project, "the pipeline did not finish");
            }
        });
    });
}

}  // namespace fm::cli
