// facemap extract FACE -o set.json [--params ...] [--intensities ...]

#include <iostream>

#include "cli_context.hpp"
#include "facemap/core/expression.hpp"
#include "facemap/io/documents.hpp"

namespace fm::cli {

void addExtractCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "extract", "Expression extraction: one expression per parameter and intensity");
    struct Options {
        std::string face;
        std::string output;
        ExtractionOptions extraction;
    };
    auto options = std::make_shared<Options>();
    command->add_option("FACE", options->face, "Shipped face name or a face file")->required();
    command->add_option("-o,--output", options->output, "Expression-set JSON to write")
        ->required();
    command->add_option("--params", options->extraction.parameters,
                        "Parameter names or globs (\"AUV*\"); default: every expressive parameter");
    command
        ->add_option("--intensities", options->extraction.intensities,
                     "Fractions of each parameter's range (negative: of its negative side)")
        ->capture_default_str();
    command->callback([&context, options] {
        context.run([&] {
            const LoadedFace loaded = context.plugins().loadFace(options->face);
            const ExpressionSet set = extractExpressions(*loaded.model, options->extraction);
            io::saveExpressionSet(options->output, set);
            std::cout << "wrote " << set.size() << " expressions of " << loaded.model->name
                      << " (" << set.vertexCount() << " vertices) to " << options->output
                      << "\n";
        });
    });
}

}  // namespace fm::cli
