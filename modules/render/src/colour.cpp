#include "facemap/render/colour.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "facemap/core/error.hpp"

namespace fm::render {

std::vector<Colour> regionVertexColours(int vertexCount, const RegionSet& regions, Colour skin) {
    const std::string origin =
        "regions of " + (regions.faceName.empty() ? std::string("a face") : regions.faceName);
    if (regions.vertexCount > 0 && regions.vertexCount != vertexCount) {
        throw Error::atField(origin, "vertexCount",
                             "the labels were made for " + std::to_string(regions.vertexCount) +
                                 " vertices, the face has " + std::to_string(vertexCount));
    }
    std::vector<Colour> colours(static_cast<std::size_t>(std::max(vertexCount, 0)), skin);
    for (const Region& region : regions.regions) {
        for (int id : region.vertices) {
            if (id < 0 || id >= vertexCount) {
                throw Error::atField(origin, "regions/" + region.name + "/vertices",
                                     "vertex id " + std::to_string(id) + " is outside 0.." +
                                         std::to_string(vertexCount - 1));
            }
            colours[static_cast<std::size_t>(id)] = region.colour;
        }
    }
    return colours;
}

Colour scalarColour(double value, double minimum, double maximum) {
    // Control points chosen to stay readable on skin-free surfaces and in print: dark blue for
    // no error through teal and yellow to red for the largest.
    static constexpr std::array<std::array<double, 3>, 5> kStops{
        {{40, 50, 140}, {30, 140, 160}, {120, 200, 90}, {245, 215, 50}, {200, 40, 30}}};
    double t = 0.0;
    if (maximum > minimum) {
        t = std::clamp((value - minimum) / (maximum - minimum), 0.0, 1.0);
    }
    const double scaled = t * static_cast<double>(kStops.size() - 1);
    const auto low = std::min(static_cast<std::size_t>(scaled), kStops.size() - 2);
    const double f = scaled - static_cast<double>(low);
    Colour colour{};
    for (std::size_t c = 0; c < 3; ++c) {
        const double channel = kStops[low][c] + f * (kStops[low + 1][c] - kStops[low][c]);
        colour[c] = static_cast<std::uint8_t>(std::lround(channel));
    }
    return colour;
}

std::vector<Colour> scalarVertexColours(const Eigen::VectorXd& values, double minimum,
                                        double maximum, Colour invalid) {
    std::vector<Colour> colours(static_cast<std::size_t>(values.size()));
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        colours[static_cast<std::size_t>(i)] =
            std::isfinite(values[i]) ? scalarColour(values[i], minimum, maximum) : invalid;
    }
    return colours;
}

}  // namespace fm::render
