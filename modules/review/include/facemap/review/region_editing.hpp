#pragma once
// Region labelling without a GUI (thesis 3.3, Fig. 10): checked edits of a RegionSet and the
// picking maths of box and brush selection on projected vertex positions. The studio's
// labelling widget calls these; undo keeps whole RegionSets, so edits need no inverse.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "facemap/core/region.hpp"

namespace fm::review {

using RegionColour = std::array<std::uint8_t, 3>;

// A colour for a new region that no region of `regions` uses yet (from a fixed palette, then
// varied hues once that is used up).
[[nodiscard]] RegionColour nextRegionColour(const RegionSet& regions);

// Each throws fm::Error (field = the region name) for an empty or duplicate name, an unknown
// region or a vertex id outside [0, regions.vertexCount).
Region& addRegion(RegionSet& regions, const std::string& name, const RegionColour& colour);
void renameRegion(RegionSet& regions, const std::string& from, const std::string& to);
void removeRegion(RegionSet& regions, const std::string& name);
void setRegionColour(RegionSet& regions, const std::string& name, const RegionColour& colour);
// Return how many vertices were actually added (already there: not counted) or removed.
int addVertices(RegionSet& regions, const std::string& name, const std::vector<int>& vertices);
int removeVertices(RegionSet& regions, const std::string& name, const std::vector<int>& vertices);
// The names of the regions a vertex belongs to, in region order.
[[nodiscard]] std::vector<std::string> regionsOfVertex(const RegionSet& regions, int vertex);

// Box selection: the vertices whose projected position (any 2D frame, e.g. widget pixels)
// lies inside the rectangle spanned by two corners, edges included. `visible` (empty: all)
// leaves out hidden vertices. Ascending ids.
[[nodiscard]] std::vector<int> verticesInRectangle(const std::vector<Eigen::Vector2d>& projected,
                                                   const Eigen::Vector2d& corner,
                                                   const Eigen::Vector2d& oppositeCorner,
                                                   const std::vector<bool>& visible = {});
// Brush: the vertices within `radius` of `centre`, boundary included.
[[nodiscard]] std::vector<int> verticesInCircle(const std::vector<Eigen::Vector2d>& projected,
                                                const Eigen::Vector2d& centre, double radius,
                                                const std::vector<bool>& visible = {});

}  // namespace fm::review
