#include "facemap/retarget/nnls.hpp"

#include <Eigen/QR>
#include <cmath>
#include <vector>

#include "facemap/core/error.hpp"

namespace fm::retarget {
namespace {

// Least squares on the passive columns only; the others stay 0.
Eigen::VectorXd solvePassive(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                             const std::vector<bool>& passive) {
    std::vector<Eigen::Index> columns;
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
        if (passive[static_cast<std::size_t>(j)]) {
            columns.push_back(j);
        }
    }
    Eigen::MatrixXd sub(a.rows(), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < columns.size(); ++k) {
        sub.col(static_cast<Eigen::Index>(k)) = a.col(columns[k]);
    }
    const Eigen::VectorXd z = sub.colPivHouseholderQr().solve(b);
    Eigen::VectorXd full = Eigen::VectorXd::Zero(a.cols());
    for (std::size_t k = 0; k < columns.size(); ++k) {
        full[columns[k]] = z[static_cast<Eigen::Index>(k)];
    }
    return full;
}

}  // namespace

NnlsResult nonNegativeLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                   double tolerance, int maxIterations) {
    if (a.rows() != b.size()) {
        throw Error("nnls: the matrix has " + std::to_string(a.rows()) + " rows, the vector " +
                    std::to_string(b.size()));
    }
    const Eigen::Index n = a.cols();
    NnlsResult result;
    result.x = Eigen::VectorXd::Zero(n);
    if (n == 0) {
        result.residual = b.norm();
        return result;
    }
    if (tolerance < 0.0) {
        tolerance = 10.0 * std::numeric_limits<double>::epsilon() * a.norm() * b.norm() *
                    static_cast<double>(std::max(a.rows(), n));
    }
    if (maxIterations <= 0) {
        maxIterations = static_cast<int>(3 * n + 10);
    }
    std::vector<bool> passive(static_cast<std::size_t>(n), false);
    Eigen::VectorXd& x = result.x;
    while (true) {
        const Eigen::VectorXd gradient = a.transpose() * (b - a * x);  // minus half the gradient
        Eigen::Index best = -1;
        double largest = tolerance;
        for (Eigen::Index j = 0; j < n; ++j) {
            if (!passive[static_cast<std::size_t>(j)] && gradient[j] > largest) {
                largest = gradient[j];
                best = j;
            }
        }
        if (best < 0) {
            break;  // Kuhn-Tucker conditions hold
        }
        if (result.iterations++ >= maxIterations) {
            result.converged = false;
            break;
        }
        passive[static_cast<std::size_t>(best)] = true;
        // Inner loop: step towards the passive solution until it is feasible.
        while (true) {
            Eigen::VectorXd z = solvePassive(a, b, passive);
            bool feasible = true;
            for (Eigen::Index j = 0; j < n; ++j) {
                if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) {
                    feasible = false;
                }
            }
            if (feasible) {
                x = z;
                break;
            }
            double alpha = 1.0;
            for (Eigen::Index j = 0; j < n; ++j) {
                if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) {
                    alpha = std::min(alpha, x[j] / (x[j] - z[j]));
                }
            }
            x += alpha * (z - x);
            for (Eigen::Index j = 0; j < n; ++j) {
                if (passive[static_cast<std::size_t>(j)] && std::abs(x[j]) <= 1e-14) {
                    passive[static_cast<std::size_t>(j)] = false;
                    x[j] = 0.0;
                }
            }
        }
    }
    result.residual = (a * x - b).norm();
    return result;
}

}  // namespace fm::retarget
