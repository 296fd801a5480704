#pragma once
// The allocation-free core of subtractive clustering, shared by subtractiveClustering() and
// the mapping runs. Data are column-major: column k of point i at columns[k * stride + i],
// with stride >= n rounded up to 4 and finite padding (the padded lanes are computed and
// dropped, so no loop has a tail).

#include <vector>

#include "facemap/fec/subclust.hpp"

namespace fm::fec::detail {

inline int paddedCount(int n) {
    return (n + 3) & ~3;
}

struct ClusterGeometry {
    int dims = 0;
    // Per dimension: 1 / r and 1 / (squash r). A dimension with r = 0 is "exact" (points
    // must coincide in it), listed in exactDims; its entries here are ignored.
    const double* inverseRadius = nullptr;
    const double* inverseSquashRadius = nullptr;
    const int* exactDims = nullptr;
    int exactCount = 0;
};

// Runs the clustering. `potential` (n) receives the final potentials, `initial` (n, may be
// null) the initial ones; `centres` is cleared and receives the centre rows in the order found
// (it never grows beyond n, so reserving n avoids any allocation); `accepted` (may be null)
// the potential of each centre when it was accepted.
void clusterColumns(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                    const ClusterShape& shape, double* potential, double* initial,
                    std::vector<int>& centres, std::vector<double>* accepted = nullptr);

}  // namespace fm::fec::detail
