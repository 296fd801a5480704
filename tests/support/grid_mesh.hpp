#pragma once
// A mesh whose vertex positions a test knows without loading a face: a flat (n+1) x (n+1) grid
// over [-1, 1]^2 in the z = 0 plane, two triangles per cell, vertex j * (n + 1) + i at
// (-1 + 2i/n, -1 + 2j/n, 0).

#include "facemap/core/mesh.hpp"

namespace fm::test {

// With `mixWinding` every other triangle is wound the other way, as in CANDIDE-3.
inline fm::Mesh gridMesh(int n, bool mixWinding = false) {
    fm::Mesh mesh;
    mesh.vertices.resize((n + 1) * (n + 1), 3);
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            mesh.vertices.row(j * (n + 1) + i) << -1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n, 0.0;
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i;
            const int b = a + 1;
            const int c = a + n + 1;
            const int d = c + 1;
            mesh.triangles.push_back({a, b, d});
            if (mixWinding && (i + j) % 2 == 0) {
                mesh.triangles.push_back({a, c, d});
            } else {
                mesh.triangles.push_back({a, d, c});
            }
        }
    }
    return mesh;
}

}  // namespace fm::test
