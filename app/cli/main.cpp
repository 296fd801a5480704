// facemap: the headless command line of FaceMap Studio.

#include <iostream>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#ifdef FACEMAP_HAVE_REVIEW_IMAGES
#include "facemap/review/report_images.hpp"
#endif

int main(int argc, char** argv) {
    CLI::App app{"FaceMap: facial expression cloning with fuzzy membership functions", "facemap"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(FACEMAP_VERSION));
    fm::cli::CliContext context;
    app.add_flag("-v,--verbose", context.verbose, "More detail on stderr");

    fm::cli::addInfoCommand(app, context);
    fm::cli::addExtractCommand(app, context);
    fm::cli::addPluginsCommand(app, context);
    fm::cli::addRunCommand(app, context);
    fm::cli::addClusterCommand(app, context);
    fm::cli::addMapCommand(app, context);
    fm::cli::addTrainCommand(app, context);
    fm::cli::addExperimentCommand(app, context);
    fm::cli::addRetargetCommand(app, context);
    fm::cli::addRetargetMapCommand(app, context);
    fm::cli::addRobotCommand(app, context);
#ifdef FACEMAP_HAVE_RENDER
    fm::cli::addRenderCommand(app, context);
#endif
#ifdef FACEMAP_HAVE_REVIEW_IMAGES
    fm::cli::addReportCommand(app, context);
    fm::review::installExportReport();  // Export nodes of `facemap run` write report.html too
#endif

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& help) {
        return app.exit(help);
    } catch (const CLI::CallForAllHelp& help) {
        return app.exit(help);
    } catch (const CLI::CallForVersion& version) {
        return app.exit(version);
    } catch (const CLI::ParseError& error) {
        app.exit(error);
        return fm::cli::kUsage;
    }
    return context.exitCode();
}
