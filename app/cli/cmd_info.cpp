// facemap info FACE [--json]: counts, parameters with ranges, regions.

#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_context.hpp"

namespace fm::cli {

void addInfoCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand("info", "Describe a face: counts, parameters, regions");
    auto face = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    command->add_option("FACE", *face, "Shipped face name (candide3, waters, arkit52) or a file")
        ->required();
    command->add_flag("--json", *json, "Print JSON instead of text");
    command->callback([&context, face, json] {
        context.run([&] {
            const LoadedFace loaded = context.plugins().loadFace(*face);
            const FaceModel& model = *loaded.model;
            if (*json) {
                nlohmann::json out;
                out["name"] = model.name;
                out["title"] = model.title;
                out["kind"] = toString(model.kind);
                out["plugin"] = loaded.pluginId;
                out["source"] = model.sourcePath;
                out["vertices"] = model.vertexCount();
                out["triangles"] = model.neutral.triangleCount();
                out["parameters"] = nlohmann::json::array();
                for (const Parameter& p : model.parameters) {
                    out["parameters"].push_back({{"name", p.name},
                                                 {"min", p.minimum},
                                                 {"max", p.maximum},
                                                 {"neutral", p.neutral},
                                                 {"group", p.group},
                                                 {"description", p.description}});
                }
                out["regions"] = nlohmann::json::array();
                if (loaded.regions) {
                    for (const Region& r : loaded.regions->regions) {
                        out["regions"].push_back(
                            {{"name", r.name}, {"vertices", r.vertices.size()}});
                    }
                }
                out["metadata"] = model.metadata;
                std::cout << out.dump(2) << "\n";
                return;
            }
            std::cout << model.name << " — " << model.title << "\n"
                      << "  kind:       " << toString(model.kind) << " (plugin "
                      << loaded.pluginId << ")\n"
                      << "  source:     " << model.sourcePath << "\n"
                      << "  vertices:   " << model.vertexCount() << "\n"
                      << "  triangles:  " << model.neutral.triangleCount() << "\n"
                      << "  parameters: " << model.parameterCount() << "\n";
            for (const Parameter& p : model.parameters) {
                std::cout << "    " << std::left << std::setw(28) << p.name << " [" << p.minimum
                          << ", " << p.maximum << "]  " << p.group
                          << (p.description.empty() ? "" : " — " + p.description) << "\n";
            }
            if (loaded.regions) {
                std::cout << "  regions:    " << loaded.regions->regions.size() << "\n";
                for (const Region& r : loaded.regions->regions) {
                    std::cout << "    " << std::left << std::setw(16) << r.name
                              << r.vertices.size() << " vertices\n";
                }
            } else {
                std::cout << "  regions:    none (no labels shipped or beside the file)\n";
            }
        });
    });
}

}  // namespace fm::cli
