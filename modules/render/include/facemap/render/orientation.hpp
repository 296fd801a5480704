#pragma once
// Consistent triangle winding and vertex normals for face meshes whose files mix windings
// (CANDIDE-3 does). Averaging normals of oppositely wound neighbours cancels them out and
// leaves dark blotches, so each connected patch is first made consistent.

#include <vector>

#include "facemap/core/mesh.hpp"

namespace fm::render {

struct OrientedTriangles {
    std::vector<Triangle> triangles;  // same triangles and order, some with two corners swapped
    int flipped = 0;                  // how many were swapped
    int components = 0;               // edge-connected patches
    int nonManifoldEdges = 0;         // edges shared by more than two triangles (not crossed)
    int conflicts = 0;                // manifold edges left inconsistent (non-orientable patch)
};

// Makes the winding consistent across every manifold edge (an edge of exactly two triangles),
// patch by patch, then turns each patch outwards: its area-weighted triangle normals point
// away from its centroid (a face mask bulges towards the viewer, a head is closed-ish), and a
// patch too flat to tell faces +Z, the canonical frame's viewer. Degenerate triangles are kept
// as they are. Triangles must name vertices of `positions`.
[[nodiscard]] OrientedTriangles orientTriangles(const Positions& positions,
                                                const std::vector<Triangle>& triangles);

// Area-weighted vertex normals (unit length). Vertices that no triangle uses, or whose
// triangles have no area, get +Z (towards the viewer).
[[nodiscard]] Positions vertexNormals(const Positions& positions,
                                      const std::vector<Triangle>& triangles);

}  // namespace fm::render
