// facemap render FACE [--regions R.json] [--param NAME=VALUE ...] [--size WxH] -o out.png
// A front view of the face, deformed by the given parameters, with its regions coloured.
// Offscreen through EGL: no display is needed.

#include <charconv>
#include <cmath>
#include <iostream>
#include <optional>

#include "cli_context.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/render/face_scene.hpp"
#include "facemap/render/offscreen.hpp"

namespace fm::cli {

namespace {

struct RenderOptions {
    std::string face;
    std::string regions;
    bool noRegions = false;
    std::vector<std::string> parameters;
    std::string size = "800x800";
    std::string output;
    std::string caption;
    bool flat = false;
    bool points = false;
    bool wireframe = false;
};

std::optional<double> parseNumber(const std::string& text) {
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [stop, error] = std::from_chars(text.data(), end, value);
    if (error != std::errc() || stop != end || !std::isfinite(value)) {
        return std::nullopt;
    }
    return value;
}

std::pair<int, int> parseSize(const std::string& text) {
    const auto cross = text.find('x');
    int width = 0;
    int height = 0;
    bool good = cross != std::string::npos;
    if (good) {
        const char* begin = text.data();
        const auto w = std::from_chars(begin, begin + cross, width);
        const auto h = std::from_chars(begin + cross + 1, begin + text.size(), height);
        good = w.ec == std::errc() && w.ptr == begin + cross && h.ec == std::errc() &&
               h.ptr == begin + text.size();
    }
    if (!good || width < 16 || height < 16 || width > 8192 || height > 8192) {
        throw CLI::ValidationError("--size", "'" + text +
                                                 "' is not WIDTHxHEIGHT with each side in "
                                                 "16..8192, e.g. 800x600");
    }
    return {width, height};
}

// NAME=VALUE pairs against the face's parameters; a bad one is a usage error naming it.
Eigen::VectorXd parameterValues(const FaceModel& face, const std::vector<std::string>& pairs) {
    Eigen::VectorXd values = face.neutralValues();
    for (const std::string& pair : pairs) {
        const auto equals = pair.find('=');
        if (equals == std::string::npos || equals == 0) {
            throw CLI::ValidationError("--param", "'" + pair + "' is not NAME=VALUE");
        }
        const std::string name = pair.substr(0, equals);
        const int index = face.parameterIndex(name);
        if (index < 0) {
            throw CLI::ValidationError("--param", "'" + name + "' is not a parameter of " +
                                                      face.name + " (facemap info " + face.name +
                                                      " lists them)");
        }
        const std::optional<double> value = parseNumber(pair.substr(equals + 1));
        if (!value) {
            throw CLI::ValidationError(
                "--param", name + ": '" + pair.substr(equals + 1) + "' is not a number");
        }
        const Parameter& parameter = face.parameters[static_cast<std::size_t>(index)];
        if (*value < parameter.minimum || *value > parameter.maximum) {
            throw CLI::ValidationError("--param", name + "=" + pair.substr(equals + 1) +
                                                      " is outside its range [" +
                                                      std::to_string(parameter.minimum) + ", " +
                                                      std::to_string(parameter.maximum) + "]");
        }
        values[index] = *value;
    }
    return values;
}

}  // namespace

void addRenderCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "render", "Front view of a face with its regions coloured, to PNG (no display needed)");
    auto options = std::make_shared<RenderOptions>();
    command->add_option("FACE", options->face, "Shipped face name or a face file")->required();
    command->add_option("-o,--output", options->output, "PNG file to write")->required();
    command->add_option("--regions", options->regions,
                        "Region labels (JSON); default: the face's shipped labels");
    command->add_flag("--no-regions", options->noRegions, "Skin colour everywhere");
    command->add_option("--param", options->parameters,
                        "NAME=VALUE, repeatable: deform the face before rendering");
    command->add_option("--size", options->size, "Image size WIDTHxHEIGHT")->capture_default_str();
    command->add_option("--caption", options->caption, "Text at the top of the image");
    command->add_flag("--flat", options->flat, "No shading: region colours exactly as labelled");
    command->add_flag("--points", options->points,
                      "Draw every vertex as a dot in its (darkened) colour");
    command->add_flag("--wireframe", options->wireframe, "Triangle edges only");
    command->callback([&context, options] {
        const auto [width, height] = parseSize(options->size);
        if (options->noRegions && !options->regions.empty()) {
            throw CLI::ValidationError("--no-regions", "cannot be combined with --regions");
        }
        std::optional<LoadedFace> loaded;
        context.run([&] { loaded = context.plugins().loadFace(options->face); });
        if (!loaded) {
            return;
        }
        // Outside context.run: a bad --param is a usage error (exit 2), not a failure.
        const Eigen::VectorXd values = parameterValues(*loaded->model, options->parameters);
        context.run([&] {
            const FaceModel& face = *loaded->model;
            std::optional<RegionSet> regions;
            if (!options->regions.empty()) {
                regions = io::loadRegions(options->regions);
            } else if (!options->noRegions) {
                regions = loaded->regions;
            }
            render::FaceScene scene;
            scene.setMesh(face.deform(values), face.neutral.triangles);
            if (regions) {
                scene.setRegionColours(*regions);
            }
            render::SurfaceStyle style;
            style.lit = !options->flat;
            scene.setSurfaceStyle(style);
            scene.setWireframe(options->wireframe);
            scene.setVertexPointsVisible(options->points, 5.0, std::nullopt);
            if (!options->caption.empty()) {
                scene.setCaption(options->caption, std::max(12, height / 40));
            }
            render::OffscreenRenderer renderer;
            const render::Image image = renderer.renderFront(scene, width, height);
            render::writePng(image, options->output);
            std::cout << "wrote " << options->output << " (" << width << "x" << height << ", "
                      << face.name << ", "
                      << (regions ? std::to_string(regions->regions.size()) : std::string("no"))
                      << " regions)\n";
            if (context.verbose) {
                const auto& orientation = scene.orientation();
                std::cerr << "facemap: renderer " << renderer.rendererName() << "; "
                          << orientation.flipped << " of " << face.neutral.triangleCount()
                          << " triangles re-wound, " << orientation.components << " patches, "
                          << orientation.nonManifoldEdges << " non-manifold edges\n";
            }
        });
    });
}

}  // namespace fm::cli
