#pragma once
// The neutral geometry of a face. Vertices are rows (x, y, z) in the canonical frame:
// +Y up, +Z out of the face towards the viewer, +X towards the viewer's right.
//
// Stored as plain arrays rather than an OpenMesh halfedge mesh because real face files
// break halfedge invariants (CANDIDE-3 has unreferenced vertices and inconsistent
// winding); OpenMesh is used where it fits: OBJ/PLY files and normals (see io).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace fm {

using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Triangle = std::array<int, 3>;

struct Mesh {
    Positions vertices;
    std::vector<Triangle> triangles;

    [[nodiscard]] int vertexCount() const { return static_cast<int>(vertices.rows()); }
    [[nodiscard]] int triangleCount() const { return static_cast<int>(triangles.size()); }
    [[nodiscard]] Eigen::AlignedBox3d bounds() const;
    [[nodiscard]] double diagonal() const;  // bounding-box diagonal, 0 for an empty mesh
    // Throws fm::Error if a triangle references a vertex that does not exist or a
    // coordinate is not finite. `origin` names the file in the message.
    void validate(const std::string& origin) const;
};

}  // namespace fm
