#pragma once
// Private to modules/io: an OBJ file as OpenMesh's reader sees it, in plain arrays, so that
// OpenMesh's headers stay in one translation unit.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace fm::io::detail {

struct OpenMeshObj {
    std::vector<Eigen::Vector3d> vertices;  // in OpenMesh's order (duplicates appended)
    std::vector<std::vector<int>> faces;    // in OpenMesh's order, each from its halfedge
};

// Reads `path` with OpenMesh's OBJ reader into a polygon mesh, its own messages silenced.
// Returns false if OpenMesh cannot read the file.
[[nodiscard]] bool readObjWithOpenMesh(const std::string& path, OpenMeshObj& out);

}  // namespace fm::io::detail
