#pragma once
// The allocation-free core of subtractive clustering, shared by subtractiveClustering() and
// the mapping runs. Data are column-major: column d of point i at columns[d * stride + i].
//
// Coincident points are merged first: they always have equal potentials, the lowest index of
// them is the one MATLAB would pick, and the revision that follows (or the rejection, repeated
// for each of them) zeroes all of them. So the result is that of the plain algorithm, and the
// kernel is evaluated once per pair of distinct points.

#include <vector>

#include "facemap/fec/subclust.hpp"

namespace fm::fec::detail {

inline int paddedCount(int n) {
    return (n + 3) & ~3;
}

struct ClusterGeometry {
    int dims = 0;
    // Per dimension: 1 / r and 1 / (squash r). A dimension with r = 0 is "exact" (points
    // must coincide in it), listed in exactDims, and has 0 in both arrays.
    const double* inverseRadius = nullptr;
    const double* inverseSquashRadius = nullptr;
    const int* exactDims = nullptr;
    int exactCount = 0;
};

// Scratch and results of one clustering; grows on first use, then allocates nothing.
struct ClusterScratch {
    struct Key2 {
        double first;
        double second;
        int row;
    };
    std::vector<Key2> keys;            // two-dimensional data: sortable copies
    std::vector<int> order;            // rows sorted by coordinates, then index
    std::vector<int> groupOf;          // per row: its group of coincident rows
    std::vector<int> representative;   // per group: its lowest row
    std::vector<double> multiplicity;  // per group, padded with 0
    std::vector<double> columns;       // per group, column-major, padded with 0
    std::vector<double> potential;     // per group: the final potential
    std::vector<double> initial;       // per group: the initial potential
    std::vector<int> centreGroups;     // the group of each centre
    int groups = 0;
    int groupStride = 0;
};

// Runs the clustering of n points; `centres` is cleared and receives the centre rows in the
// order found (reserve n to avoid allocating); `accepted` (may be null) the potential of each
// centre when it was accepted. Potentials per row: scratch.potential[scratch.groupOf[i]].
void clusterColumns(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                    const ClusterShape& shape, ClusterScratch& scratch, std::vector<int>& centres,
                    std::vector<double>* accepted = nullptr);

}  // namespace fm::fec::detail
