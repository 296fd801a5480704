#include "cli_context.hpp"

#include <iostream>

#include "facemap/core/error.hpp"
#include "facemap/core/progress.hpp"

namespace fm::cli {

PluginManager& CliContext::plugins() {
    if (!plugins_) {
        plugins_ = std::make_unique<PluginManager>();
        plugins_->loadDefaults();
        if (verbose) {
            for (const PluginRefusal& refusal : plugins_->refusals()) {
                std::cerr << "facemap: plugin refused: " << refusal.file.string() << ": "
                          << refusal.reason << "\n";
            }
        }
    }
    return *plugins_;
}

void CliContext::run(const std::function<void()>& body) {
    try {
        body();
    } catch (const Error& error) {
        std::cerr << "facemap: error: " << error.what() << "\n";
        exitCode_ = kFailure;
    } catch (const Cancelled&) {
        std::cerr << "facemap: cancelled\n";
        exitCode_ = kFailure;
    } catch (const std::exception& error) {
        std::cerr << "facemap: error: " << error.what() << "\n";
        exitCode_ = kFailure;
    }
}

}  // namespace fm::cli
