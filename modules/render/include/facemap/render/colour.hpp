#pragma once
// Per-vertex colours for face displays: region labels, scalar fields (reconstruction error).
// Plain data, no VTK, so tools and tests can compute them without a renderer.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "facemap/core/region.hpp"

namespace fm::render {

using Colour = std::array<std::uint8_t, 3>;

// Unlabelled vertices: a light, slightly warm grey that every region colour stands out from.
inline constexpr Colour kSkinColour{222, 198, 180};
inline constexpr Colour kBackgroundColour{38, 41, 48};

// One colour per vertex: the region's colour for its vertices, `skin` elsewhere. Where regions
// overlap the later region wins. Throws fm::Error if the labels were made for another vertex
// count or name a vertex outside [0, vertexCount).
[[nodiscard]] std::vector<Colour> regionVertexColours(int vertexCount, const RegionSet& regions,
                                                      Colour skin = kSkinColour);

// A sequential colour map (dark blue -> teal -> yellow -> red) over [minimum, maximum];
// values outside are clamped, non-finite values get `invalid`. minimum == maximum maps
// everything to the low end.
[[nodiscard]] Colour scalarColour(double value, double minimum, double maximum);
[[nodiscard]] std::vector<Colour> scalarVertexColours(const Eigen::VectorXd& values, double minimum,
                                                      double maximum,
                                                      Colour invalid = {128, 128, 128});

}  // namespace fm::render
