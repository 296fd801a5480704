#include "facemap/core/mesh.hpp"

#include <cmath>
#include <string>

#include "facemap/core/error.hpp"

namespace fm {

Eigen::AlignedBox3d Mesh::bounds() const {
    Eigen::AlignedBox3d box;
    for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
        box.extend(vertices.row(i).transpose());
    }
    return box;
}

double Mesh::diagonal() const {
    if (vertices.rows() == 0) {
        return 0.0;
    }
    return bounds().diagonal().norm();
}

void Mesh::validate(const std::string& origin) const {
    for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
        if (!vertices.row(i).allFinite()) {
            throw Error::atField(origin, "vertex " + std::to_string(i),
                                 "vertex coordinate is not a finite number");
        }
    }
    const int count = vertexCount();
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        for (int corner : triangles[t]) {
            if (corner < 0 || corner >= count) {
                throw Error::atField(origin, "triangle " + std::to_string(t),
                                     "vertex index " + std::to_string(corner) +
                                         " is outside 0.." + std::to_string(count - 1));
            }
        }
    }
}

}  // namespace fm
