// facemap plugins: what was loaded, what was refused and why.

#include <iostream>

#include "cli_context.hpp"

namespace fm::cli {

void addPluginsCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand("plugins", "List loaded and refused plugins");
    command->callback([&context] {
        context.run([&] {
            PluginManager& plugins = context.plugins();
            std::cout << "plugin folder: " << PluginManager::defaultPluginDirectory().string()
                      << "\n";
            for (const PluginInfo& info : plugins.plugins()) {
                std::cout << "  " << info.id << " " << info.version << " (" << info.kind
                          << ") — " << info.name << ": " << info.description << "\n";
            }
            for (const ShippedFace& face : plugins.shippedFaces()) {
                std::cout << "  face " << face.name << " <- " << face.path.string() << "\n";
            }
            for (const PluginRefusal& refusal : plugins.refusals()) {
                std::cout << "  refused " << refusal.file.string() << ": " << refusal.reason
                          << "\n";
            }
        });
    });
}

}  // namespace fm::cli
