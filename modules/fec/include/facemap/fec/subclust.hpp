#pragma once
// Subtractive clustering (Chiu 1994) with the semantics of MATLAB's `subclust`
// (ALGORITHM.md §5). Centres are data rows, returned exactly and in the order found.
//
// Degenerate cases are exact and never NaN: a radius of 0 (scalar or per dimension) is the
// limit r -> 0+, where the kernel is 1 between coincident points and 0 otherwise; no points
// give no centres; one point, all points equal and zero-range columns are ordinary input.

#include <Eigen/Core>
#include <vector>

namespace fm::fec {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

enum class ClusterBounds {
    Auto,      // per-column data minimum and maximum (MATLAB's default)
    Explicit,  // SubclustOptions::minimum / maximum; normalised values are clipped to [0, 1]
    None,      // no normalisation: radii are in data units
};

// The three shape options shared by every clustering of the mapping.
struct ClusterShape {
    double squash = 1.25;  // neighbourhood of potential revision, relative to the radius
    double accept = 0.5;   // potential ratio above which a point is always accepted
    double reject = 0.15;  // potential ratio at or below which the search stops
};

struct SubclustOptions {
    // One radius for every dimension (size 1) or one per dimension; each >= 0 and finite.
    Eigen::VectorXd radius = Eigen::VectorXd::Constant(1, 0.5);
    ClusterBounds bounds = ClusterBounds::Auto;
    Eigen::VectorXd minimum;  // per column, for ClusterBounds::Explicit
    Eigen::VectorXd maximum;
    ClusterShape shape;
};

struct SubclustResult {
    std::vector<int> centreRows;             // data row of each centre, in the order found
    RowMatrix centres;                       // those rows, copied exactly
    std::vector<double> acceptedPotentials;  // each centre's potential when it was accepted
    Eigen::VectorXd initialPotentials;
    Eigen::VectorXd finalPotentials;  // after the last revision / rejection
};

// Throws fm::Error for a negative or non-finite radius, a radius or bounds vector of the
// wrong size, explicit bounds with maximum < minimum, non-finite data or squash <= 0.
[[nodiscard]] SubclustResult subtractiveClustering(const RowMatrix& data,
                                                   const SubclustOptions& options);

// Index of the centre nearest to `point` (Euclidean, in data units); ties go to the lower
// centre index. `centres` must not be empty.
[[nodiscard]] int nearestCentre(const Eigen::Ref<const Eigen::RowVectorXd>& point,
                                const RowMatrix& centres);

}  // namespace fm::fec
