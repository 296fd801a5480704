#pragma once
// Non-negative least squares, min |A x - b| subject to x >= 0 (Lawson & Hanson 1974,
// "Solving Least Squares Problems", ch. 23): an active-set method that moves one variable at
// a time into the passive set and solves the unconstrained problem on it. Eigen has none.

#include <Eigen/Core>

namespace fm::retarget {

struct NnlsResult {
    Eigen::VectorXd x;
    double residual = 0.0;  // |A x - b|
    int iterations = 0;
    bool converged = true;  // false: the iteration limit was hit (x is still feasible)
};

// `tolerance`: a gradient component must exceed it to free a variable (scaled by |A| |b|
// internally when negative, the default).
[[nodiscard]] NnlsResult nonNegativeLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                                 double tolerance = -1.0, int maxIterations = 0);

}  // namespace fm::retarget
