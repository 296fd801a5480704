#pragma once
// Shared plumbing of the `facemap` subcommands: plugin loading, exit codes, output.

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "facemap/plugin/plugin_manager.hpp"

namespace fm::cli {

enum ExitCode : int { kOk = 0, kFailure = 1, kUsage = 2 };

class CliContext {
public:
    // Plugins load on first use, so `--help` and commands that need no face stay fast.
    PluginManager& plugins();
    // Runs a command body: fm::Error and other exceptions become a message on stderr and
    // exit code 1.
    void run(const std::function<void()>& body);
    [[nodiscard]] int exitCode() const { return exitCode_; }
    bool verbose = false;

private:
    std::unique_ptr<PluginManager> plugins_;
    int exitCode_ = kOk;
};

// Each subcommand lives in its own file and registers itself here.
void addInfoCommand(CLI::App& app, CliContext& context);
void addExtractCommand(CLI::App& app, CliContext& context);
void addPluginsCommand(CLI::App& app, CliContext& context);
void addRunCommand(CLI::App& app, CliContext& context);
void addClusterCommand(CLI::App& app, CliContext& context);
void addMapCommand(CLI::App& app, CliContext& context);
void addTrainCommand(CLI::App& app, CliContext& context);
void addExperimentCommand(CLI::App& app, CliContext& context);
void addRetargetCommand(CLI::App& app, CliContext& context);
void addRetargetMapCommand(CLI::App& app, CliContext& context);
void addRobotCommand(CLI::App& app, CliContext& context);
void addRenderCommand(CLI::App& app, CliContext& context);  // GUI builds: FACEMAP_HAVE_RENDER
void addReportCommand(CLI::App& app, CliContext& context);  // FACEMAP_HAVE_REVIEW_IMAGES

}  // namespace fm::cli
