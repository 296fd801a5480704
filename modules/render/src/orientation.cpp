#include "facemap/render/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

namespace fm::render {

namespace {

struct EdgeUse {
    int triangle;
    bool forward;  // the triangle walks the edge from its lower to its higher vertex id
};

std::uint64_t edgeKey(int a, int b) {
    const auto low = static_cast<std::uint32_t>(std::min(a, b));
    const auto high = static_cast<std::uint32_t>(std::max(a, b));
    return (static_cast<std::uint64_t>(low) << 32) | high;
}

bool degenerate(const Triangle& t) {
    return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

// Twice the area times the unit normal of triangle t as wound after `flipped`.
Eigen::Vector3d areaNormal(const Positions& positions, const Triangle& t, bool flipped) {
    const Eigen::Vector3d a = positions.row(t[0]).transpose();
    const Eigen::Vector3d b = positions.row(t[1]).transpose();
    const Eigen::Vector3d c = positions.row(t[2]).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    return flipped ? Eigen::Vector3d(-n) : n;
}

// Positive when the patch's normals point away from its centroid; for a patch too flat for
// that to mean anything, the sign of its normals' z.
double outwardScore(const Positions& positions, const std::vector<Triangle>& triangles,
                    const std::vector<int>& patch, const std::vector<int>& flip) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double area = 0.0;
    Eigen::AlignedBox3d box;
    for (int t : patch) {
        const Triangle& tri = triangles[static_cast<std::size_t>(t)];
        const double weight = areaNormal(positions, tri, false).norm();
        for (int corner : tri) {
            centroid += weight / 3.0 * positions.row(corner).transpose();
            box.extend(positions.row(corner).transpose());
        }
        area += weight;
    }
    if (!(area > 0.0)) {
        return 0.0;
    }
    centroid /= area;
    double away = 0.0;
    double towardsViewer = 0.0;
    for (int t : patch) {
        const Triangle& tri = triangles[static_cast<std::size_t>(t)];
        const Eigen::Vector3d n =
            areaNormal(positions, tri, flip[static_cast<std::size_t>(t)] == 1);
        const Eigen::Vector3d middle =
            (positions.row(tri[0]) + positions.row(tri[1]) + positions.row(tri[2])).transpose() /
            3.0;
        away += n.dot(middle - centroid);
        towardsViewer += n.z();
    }
    // `away` scales with area times size; below this the patch is flat for our purposes.
    const double flat = 1e-6 * area * box.diagonal().norm();
    return std::abs(away) > flat ? away : towardsViewer;
}

}  // namespace

OrientedTriangles orientTriangles(const Positions& positions,
                                  const std::vector<Triangle>& triangles) {
    OrientedTriangles result;
    result.triangles = triangles;
    const int count = static_cast<int>(triangles.size());

    std::unordered_map<std::uint64_t, std::vector<EdgeUse>> edges;
    edges.reserve(triangles.size() * 2);
    for (int t = 0; t < count; ++t) {
        if (degenerate(triangles[static_cast<std::size_t>(t)])) {
            continue;
        }
        for (int corner = 0; corner < 3; ++corner) {
            const int a = triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(corner)];
            const int b =
                triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>((corner + 1) % 3)];
            edges[edgeKey(a, b)].push_back({t, a < b});
        }
    }
    for (const auto& [key, uses] : edges) {
        if (uses.size() > 2) {
            ++result.nonManifoldEdges;
        }
    }

    // Flood fill over manifold edges. flip[t] says whether t is swapped relative to the file;
    // neighbours must walk their shared edge in opposite directions after flipping.
    std::vector<int> flip(static_cast<std::size_t>(count), -1);
    std::vector<int> patch;
    std::vector<int> queue;
    for (int seed = 0; seed < count; ++seed) {
        if (flip[static_cast<std::size_t>(seed)] != -1) {
            continue;
        }
        ++result.components;
        patch.clear();
        queue.assign(1, seed);
        flip[static_cast<std::size_t>(seed)] = 0;
        while (!queue.empty()) {
            const int t = queue.back();
            queue.pop_back();
            patch.push_back(t);
            const Triangle& tri = triangles[static_cast<std::size_t>(t)];
            if (degenerate(tri)) {
                continue;
            }
            for (int corner = 0; corner < 3; ++corner) {
                const int a = tri[static_cast<std::size_t>(corner)];
                const int b = tri[static_cast<std::size_t>((corner + 1) % 3)];
                const std::vector<EdgeUse>& uses = edges[edgeKey(a, b)];
                if (uses.size() != 2) {
                    continue;
                }
                const EdgeUse& mine = uses[0].triangle == t ? uses[0] : uses[1];
                const EdgeUse& other = uses[0].triangle == t ? uses[1] : uses[0];
                if (other.triangle == t) {
                    continue;  // the same triangle twice: not a real neighbour
                }
                // Same direction in the file means exactly one of the two must be swapped.
                const int wanted =
                    flip[static_cast<std::size_t>(t)] ^ (mine.forward == other.forward ? 1 : 0);
                int& theirs = flip[static_cast<std::size_t>(other.triangle)];
                if (theirs == -1) {
                    theirs = wanted;
                    queue.push_back(other.triangle);
                }
            }
        }
        if (outwardScore(positions, triangles, patch, flip) < 0.0) {
            for (int t : patch) {
                flip[static_cast<std::size_t>(t)] ^= 1;
            }
        }
    }

    for (int t = 0; t < count; ++t) {
        if (flip[static_cast<std::size_t>(t)] == 1) {
            std::swap(result.triangles[static_cast<std::size_t>(t)][1],
                      result.triangles[static_cast<std::size_t>(t)][2]);
            ++result.flipped;
        }
    }
    // Edges still walked the same way by both triangles: the patch cannot be oriented.
    for (const auto& [key, uses] : edges) {
        if (uses.size() != 2 || uses[0].triangle == uses[1].triangle) {
            continue;
        }
        const bool first =
            uses[0].forward != (flip[static_cast<std::size_t>(uses[0].triangle)] == 1);
        const bool second =
            uses[1].forward != (flip[static_cast<std::size_t>(uses[1].triangle)] == 1);
        if (first == second) {
            ++result.conflicts;
        }
    }
    return result;
}

Positions vertexNormals(const Positions& positions, const std::vector<Triangle>& triangles) {
    Positions normals = Positions::Zero(positions.rows(), 3);
    for (const Triangle& t : triangles) {
        const Eigen::Vector3d a = positions.row(t[0]).transpose();
        const Eigen::Vector3d b = positions.row(t[1]).transpose();
        const Eigen::Vector3d c = positions.row(t[2]).transpose();
        // The unnormalised cross product is twice the area: area weighting for free.
        const Eigen::Vector3d n = (b - a).cross(c - a);
        for (int corner : t) {
            normals.row(corner) += n.transpose();
        }
    }
    for (Eigen::Index i = 0; i < normals.rows(); ++i) {
        const double length = normals.row(i).norm();
        if (length > 0.0 && std::isfinite(length)) {
            normals.row(i) /= length;
        } else {
            normals.row(i) << 0.0, 0.0, 1.0;
        }
    }
    return normals;
}

}  // namespace fm::render
