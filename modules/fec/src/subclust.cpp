#include "facemap/fec/subclust.hpp"

#include <cmath>
#include <limits>

#include "facemap/core/error.hpp"
#include "kernel.hpp"
#include "subclust_core.hpp"

namespace fm::fec {
namespace detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Squared radius-scaled distance of the four points at `first` to point `other`; exact
// dimensions that differ make it infinite (the r -> 0+ limit).
template <int StaticDims>
inline Double4 scaledDistance4(const double* columns, int stride, int first, int other,
                               const ClusterGeometry& geometry, const double* inverse) noexcept {
    const int dims = StaticDims >= 0 ? StaticDims : geometry.dims;
    Double4 q = broadcast4(0.0);
    for (int d = 0; d < dims; ++d) {
        const double* column = columns + static_cast<std::ptrdiff_t>(d) * stride;
        const Double4 t = (load4(column + first) - column[other]) * inverse[d];
        q += t * t;
    }
    for (int e = 0; e < geometry.exactCount; ++e) {
        const double* column =
            columns + static_cast<std::ptrdiff_t>(geometry.exactDims[e]) * stride;
        const Int4 differs = load4(column + first) != column[other];
        q = differs ? broadcast4(kInf) : q;
    }
    return q;
}

template <int StaticDims>
void initialPotentials(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                       double* potential) noexcept {
    for (int first = 0; first < n; first += 4) {
        Double4 sum = broadcast4(0.0);
        // Every lane sums its terms in index order, so coincident points get identical
        // potentials and ties really go to the lower index.
        for (int other = 0; other < n; ++other) {
            const Double4 q = scaledDistance4<StaticDims>(columns, stride, first, other, geometry,
                                                          geometry.inverseRadius);
            sum += expNonPositive4(-4.0 * q);
        }
        store4(potential + first, sum);
    }
}

template <int StaticDims>
void revisePotentials(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                      int centre, double centrePotential, double* potential) noexcept {
    const Double4 zero = broadcast4(0.0);
    for (int first = 0; first < n; first += 4) {
        const Double4 q = scaledDistance4<StaticDims>(columns, stride, first, centre, geometry,
                                                      geometry.inverseSquashRadius);
        Double4 revised = load4(potential + first) - centrePotential * expNonPositive4(-4.0 * q);
        revised = revised < zero ? zero : revised;
        store4(potential + first, revised);
    }
}

double nearestCentreDistance(const double* columns, int stride, const ClusterGeometry& geometry,
                             int point, const std::vector<int>& centres) noexcept {
    double best = kInf;  // far from every centre when there is none yet
    for (int centre : centres) {
        double q = 0.0;
        for (int d = 0; d < geometry.dims; ++d) {
            const double* column = columns + static_cast<std::ptrdiff_t>(d) * stride;
            const double t = (column[point] - column[centre]) * geometry.inverseRadius[d];
            q += t * t;
        }
        for (int e = 0; e < geometry.exactCount; ++e) {
            const double* column =
                columns + static_cast<std::ptrdiff_t>(geometry.exactDims[e]) * stride;
            if (column[point] != column[centre]) {
                q = kInf;
            }
        }
        if (q < best) {
            best = q;
        }
    }
    return std::sqrt(best);
}

int argMax(const double* values, int n, double& maximum) noexcept {
    int best = 0;
    maximum = values[0];
    for (int i = 1; i < n; ++i) {
        if (values[i] > maximum) {
            maximum = values[i];
            best = i;
        }
    }
    return best;
}

template <int StaticDims>
void clusterImpl(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                 const ClusterShape& shape, double* potential, double* initial,
                 std::vector<int>& centres, std::vector<double>* accepted) {
    centres.clear();
    if (accepted != nullptr) {
        accepted->clear();
    }
    if (n == 0) {
        return;
    }
    initialPotentials<StaticDims>(columns, n, stride, geometry, potential);
    if (initial != nullptr) {
        for (int i = 0; i < n; ++i) {
            initial[i] = potential[i];
        }
    }
    double maximum = 0.0;
    int candidate = argMax(potential, n, maximum);
    const double reference = maximum;  // >= 1: every point's own kernel is 1
    while (maximum > 0.0) {
        const double ratio = maximum / reference;
        bool accept = false;
        if (ratio > shape.accept) {
            accept = true;
        } else if (ratio > shape.reject) {
            const double nearest =
                nearestCentreDistance(columns, stride, geometry, candidate, centres);
            accept = ratio + nearest >= 1.0;
        } else {
            break;
        }
        if (accept) {
            centres.push_back(candidate);
            if (accepted != nullptr) {
                accepted->push_back(maximum);
            }
            revisePotentials<StaticDims>(columns, n, stride, geometry, candidate, maximum,
                                         potential);
        } else {
            potential[candidate] = 0.0;
        }
        candidate = argMax(potential, n, maximum);
    }
}

}  // namespace

void clusterColumns(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                    const ClusterShape& shape, double* potential, double* initial,
                    std::vector<int>& centres, std::vector<double>* accepted) {
    switch (geometry.dims) {
        case 2:
            clusterImpl<2>(columns, n, stride, geometry, shape, potential, initial, centres,
                           accepted);
            break;
        case 17:
            clusterImpl<17>(columns, n, stride, geometry, shape, potential, initial, centres,
                            accepted);
            break;
        default:
            clusterImpl<-1>(columns, n, stride, geometry, shape, potential, initial, centres,
                            accepted);
            break;
    }
}

}  // namespace detail

namespace {

const char* const kOrigin = "subtractive clustering";

void checkShape(const ClusterShape& shape) {
    if (!(std::isfinite(shape.squash) && shape.squash > 0.0)) {
        throw Error::atField(kOrigin, "squash", "must be a finite number > 0");
    }
    if (!std::isfinite(shape.accept)) {
        throw Error::atField(kOrigin, "accept", "must be a finite number");
    }
    if (!std::isfinite(shape.reject)) {
        throw Error::atField(kOrigin, "reject", "must be a finite number");
    }
}

}  // namespace

SubclustResult subtractiveClustering(const RowMatrix& data, const SubclustOptions& options) {
    const int n = static_cast<int>(data.rows());
    const int dims = static_cast<int>(data.cols());
    checkShape(options.shape);
    if (!data.allFinite()) {
        for (int i = 0; i < n; ++i) {
            for (int k = 0; k < dims; ++k) {
                if (!std::isfinite(data(i, k))) {
                    throw Error::atField(
                        kOrigin,
                        "data row " + std::to_string(i + 1) + ", column " + std::to_string(k + 1),
                        "is not a finite number");
                }
            }
        }
    }
    const Eigen::Index radii = options.radius.size();
    if (radii != 1 && radii != dims) {
        throw Error::atField(kOrigin, "radius",
                             "has " + std::to_string(radii) + " values for " +
                                 std::to_string(dims) + " columns (give 1 or one per column)");
    }
    for (Eigen::Index k = 0; k < radii; ++k) {
        if (!(std::isfinite(options.radius[k]) && options.radius[k] >= 0.0)) {
            throw Error::atField(kOrigin, "radius", "must be finite and >= 0");
        }
    }
    if (options.bounds == ClusterBounds::Explicit) {
        if (options.minimum.size() != dims || options.maximum.size() != dims) {
            throw Error::atField(
                kOrigin, "bounds",
                "explicit bounds need " + std::to_string(dims) + " minima and maxima");
        }
        for (int k = 0; k < dims; ++k) {
            if (!std::isfinite(options.minimum[k]) || !std::isfinite(options.maximum[k])) {
                throw Error::atField(kOrigin, "bounds", "a bound is not a finite number");
            }
            if (options.maximum[k] < options.minimum[k]) {
                throw Error::atField(
                    kOrigin, "bounds",
                    "column " + std::to_string(k + 1) + " has its maximum below its minimum");
            }
        }
    }

    // Normalise into the unit box, column-major and padded for the core.
    const int stride = detail::paddedCount(n);
    std::vector<double> columns(static_cast<std::size_t>(stride) * static_cast<std::size_t>(dims),
                                0.0);
    for (int k = 0; k < dims; ++k) {
        double low = 0.0;
        double high = 0.0;
        if (options.bounds == ClusterBounds::Auto && n > 0) {
            low = data.col(k).minCoeff();
            high = data.col(k).maxCoeff();
        } else if (options.bounds == ClusterBounds::Explicit) {
            low = options.minimum[k];
            high = options.maximum[k];
        }
        double* column = columns.data() + static_cast<std::ptrdiff_t>(k) * stride;
        for (int i = 0; i < n; ++i) {
            const double x = data(i, k);
            double u = x;
            if (options.bounds != ClusterBounds::None) {
                if (high > low) {
                    u = (x - low) / (high - low);
                    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);  // MATLAB clips to the box
                } else {
                    // A zero-width range: the limit of clipping as the width goes to 0.
                    u = x <= low ? 0.0 : 1.0;
                }
            }
            column[i] = u;
        }
    }

    std::vector<double> inverse(static_cast<std::size_t>(dims), 0.0);
    std::vector<double> inverseSquash(static_cast<std::size_t>(dims), 0.0);
    std::vector<int> exact;
    for (int k = 0; k < dims; ++k) {
        const double r = options.radius[radii == 1 ? 0 : k];
        const double ir = 1.0 / r;
        const double irs = 1.0 / (options.shape.squash * r);
        if (r == 0.0 || !std::isfinite(ir) || !std::isfinite(irs)) {
            exact.push_back(k);  // r -> 0+: only coincident values are neighbours
        } else {
            inverse[static_cast<std::size_t>(k)] = ir;
            inverseSquash[static_cast<std::size_t>(k)] = irs;
        }
    }
    detail::ClusterGeometry geometry;
    geometry.dims = dims;
    geometry.inverseRadius = inverse.data();
    geometry.inverseSquashRadius = inverseSquash.data();
    geometry.exactDims = exact.data();
    geometry.exactCount = static_cast<int>(exact.size());

    std::vector<double> potential(static_cast<std::size_t>(stride), 0.0);
    std::vector<double> initial(static_cast<std::size_t>(stride), 0.0);
    SubclustResult result;
    result.centreRows.reserve(static_cast<std::size_t>(n));
    detail::clusterColumns(columns.data(), n, stride, geometry, options.shape, potential.data(),
                           initial.data(), result.centreRows, &result.acceptedPotentials);
    result.initialPotentials = Eigen::Map<const Eigen::VectorXd>(initial.data(), n);
    result.finalPotentials = Eigen::Map<const Eigen::VectorXd>(potential.data(), n);
    result.centres.resize(static_cast<Eigen::Index>(result.centreRows.size()), dims);
    for (std::size_t c = 0; c < result.centreRows.size(); ++c) {
        result.centres.row(static_cast<Eigen::Index>(c)) = data.row(result.centreRows[c]);
    }
    return result;
}

int nearestCentre(const Eigen::Ref<const Eigen::RowVectorXd>& point, const RowMatrix& centres) {
    if (centres.rows() == 0) {
        throw Error::atField(kOrigin, "centres", "there is no centre to be nearest to");
    }
    int best = 0;
    double bestDistance = (centres.row(0) - point).squaredNorm();
    for (Eigen::Index c = 1; c < centres.rows(); ++c) {
        const double distance = (centres.row(c) - point).squaredNorm();
        if (distance < bestDistance) {
            bestDistance = distance;
            best = static_cast<int>(c);
        }
    }
    return best;
}

}  // namespace fm::fec
