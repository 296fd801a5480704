#include "facemap/fec/subclust.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "facemap/core/error.hpp"
#include "kernel.hpp"
#include "subclust_core.hpp"

namespace fm::fec {
namespace detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename T>
void sizeAtLeast(std::vector<T>& v, std::size_t n) {
    if (v.size() < n) {
        v.resize(n);
    }
}

// Squared radius-scaled distance of the four groups at `first` to group `other`; exact
// dimensions that differ make it infinite (the r -> 0+ limit).
template <int StaticDims>
FACEMAP_ALWAYS_INLINE Double4 scaledDistance4(const double* columns, int stride, int first,
                                              int other, const ClusterGeometry& geometry,
                                              const double* inverse) noexcept {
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

// P_u = m_u + sum over the other groups v of m_v K(u, v), each pair's kernel computed once.
template <int StaticDims>
FACEMAP_HOT void groupPotentials(const double* columns, int groups, int stride,
                                 const ClusterGeometry& geometry, const double* multiplicity,
                                 double* potential) noexcept {
    for (int u = 0; u < groups; ++u) {
        potential[u] = multiplicity[u];
    }
    if (geometry.exactCount == geometry.dims && geometry.dims > 0) {
        return;  // radius 0: distinct groups never see each other
    }
    // Groups are sorted by their first coordinate. Once it alone puts the kernel below
    // e^-708 (where expNonPositive4 returns exactly 0), so it does for every later group:
    // stopping there changes no bit of any sum.
    // (With no dimension at all every point coincides: there is a single group.)
    const bool firstExact = geometry.dims == 0 || geometry.inverseRadius[0] == 0.0;
    const double reach = firstExact ? 0.0 : 13.31 / geometry.inverseRadius[0];
    const double* first = columns;
    for (int u = 0; u < groups; ++u) {
        Double4 own = broadcast4(0.0);
        const Double4 mu = broadcast4(multiplicity[u]);
        // Lanes past the last group have multiplicity 0 and land in the padding.
        for (int v = u + 1; v < groups; v += 4) {
            if (first[v] - first[u] > reach) {
                break;
            }
            const Double4 q = scaledDistance4<StaticDims>(columns, stride, v, u, geometry,
                                                          geometry.inverseRadius);
            const Double4 k = expNonPositive4(-4.0 * q);
            store4(potential + v, load4(potential + v) + mu * k);
            own += load4(multiplicity + v) * k;
        }
        potential[u] += horizontalSum(own);
    }
}

template <int StaticDims>
FACEMAP_HOT void revisePotentials(const double* columns, int groups, int stride,
                                  const ClusterGeometry& geometry, int centre,
                                  double centrePotential, double* potential) noexcept {
    const Double4 zero = broadcast4(0.0);
    for (int first = 0; first < groups; first += 4) {
        const Double4 q = scaledDistance4<StaticDims>(columns, stride, first, centre, geometry,
                                                      geometry.inverseSquashRadius);
        Double4 revised = load4(potential + first) - centrePotential * expNonPositive4(-4.0 * q);
        revised = revised < zero ? zero : revised;
        store4(potential + first, revised);
    }
}

// The group of highest potential. Potentials within a relative 2^-36 of the highest count as
// equal and go to the lowest row: mirror-image points of a symmetric face have equal
// potentials in exact arithmetic, and the order of the sums must not be what picks one.
int argMax(const double* potential, const int* representative, int groups,
           double& maximum) noexcept {
    double highest = potential[0];
    for (int u = 1; u < groups; ++u) {
        highest = std::max(highest, potential[u]);
    }
    const double floor = highest - highest * 0x1p-36;
    int best = -1;
    for (int u = 0; u < groups; ++u) {
        if (potential[u] >= floor && (best < 0 || representative[u] < representative[best])) {
            best = u;
        }
    }
    maximum = potential[best];
    return best;
}

// Merges coincident rows into groups (sorted by coordinates), filling the scratch.
void groupRows(const double* columns, int n, int stride, int dims, ClusterScratch& s) {
    sizeAtLeast(s.order, static_cast<std::size_t>(n));
    sizeAtLeast(s.groupOf, static_cast<std::size_t>(n));
    if (dims == 2) {
        // The error points of the dynamic stage: sort the keys themselves, not indices.
        sizeAtLeast(s.keys, static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            s.keys[static_cast<std::size_t>(i)] = {columns[i], columns[stride + i], i};
        }
        std::sort(s.keys.begin(), s.keys.begin() + n,
                  [](const ClusterScratch::Key2& p, const ClusterScratch::Key2& q) {
                      return p.first != q.first
                                 ? p.first < q.first
                                 : (p.second != q.second ? p.second < q.second : p.row < q.row);
                  });
        for (int i = 0; i < n; ++i) {
            s.order[static_cast<std::size_t>(i)] = s.keys[static_cast<std::size_t>(i)].row;
        }
    } else {
        for (int i = 0; i < n; ++i) {
            s.order[static_cast<std::size_t>(i)] = i;
        }
        auto compare = [&](int p, int q) {
            for (int d = 0; d < dims; ++d) {
                const double a = columns[static_cast<std::ptrdiff_t>(d) * stride + p];
                const double b = columns[static_cast<std::ptrdiff_t>(d) * stride + q];
                if (a != b) {
                    return a < b;
                }
            }
            return p < q;
        };
        std::sort(s.order.begin(), s.order.begin() + n, compare);
    }
    auto same = [&](int p, int q) {
        for (int d = 0; d < dims; ++d) {
            if (columns[static_cast<std::ptrdiff_t>(d) * stride + p] !=
                columns[static_cast<std::ptrdiff_t>(d) * stride + q]) {
                return false;
            }
        }
        return true;
    };
    // Count groups first so the group arrays get their final, padded stride.
    int groups = 0;
    for (int k = 0; k < n; ++k) {
        if (k == 0 ||
            !same(s.order[static_cast<std::size_t>(k - 1)], s.order[static_cast<std::size_t>(k)])) {
            ++groups;
        }
    }
    s.groups = groups;
    s.groupStride = paddedCount(groups) + 4;  // room for the 4-lane overhang of the last group
    sizeAtLeast(s.representative, static_cast<std::size_t>(groups));
    sizeAtLeast(s.multiplicity, static_cast<std::size_t>(s.groupStride));
    sizeAtLeast(s.potential, static_cast<std::size_t>(s.groupStride));
    sizeAtLeast(s.initial, static_cast<std::size_t>(groups));
    sizeAtLeast(s.columns,
                static_cast<std::size_t>(s.groupStride) * static_cast<std::size_t>(dims));
    std::fill(s.multiplicity.begin(), s.multiplicity.begin() + s.groupStride, 0.0);
    std::fill(s.columns.begin(),
              s.columns.begin() + static_cast<std::ptrdiff_t>(s.groupStride) * dims, 0.0);
    int g = -1;
    for (int k = 0; k < n; ++k) {
        const int row = s.order[static_cast<std::size_t>(k)];
        if (k == 0 || !same(s.order[static_cast<std::size_t>(k - 1)], row)) {
            ++g;
            s.representative[static_cast<std::size_t>(g)] = row;  // sorted by index within
            for (int d = 0; d < dims; ++d) {
                s.columns[static_cast<std::size_t>(d) * static_cast<std::size_t>(s.groupStride) +
                          static_cast<std::size_t>(g)] =
                    columns[static_cast<std::ptrdiff_t>(d) * stride + row];
            }
        }
        s.multiplicity[static_cast<std::size_t>(g)] += 1.0;
        s.groupOf[static_cast<std::size_t>(row)] = g;
    }
}

template <int StaticDims>
void clusterImpl(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                 const ClusterShape& shape, ClusterScratch& s, std::vector<int>& centres,
                 std::vector<double>* accepted) {
    centres.clear();
    if (accepted != nullptr) {
        accepted->clear();
    }
    s.groups = 0;
    if (n == 0) {
        return;
    }
    groupRows(columns, n, stride, geometry.dims, s);
    const int groups = s.groups;
    const double* data = s.columns.data();
    const int groupStride = s.groupStride;
    double* potential = s.potential.data();
    groupPotentials<StaticDims>(data, groups, groupStride, geometry, s.multiplicity.data(),
                                potential);
    std::copy_n(potential, groups, s.initial.data());
    // `centres` holds rows for the caller; the middle test needs the groups of the centres.
    sizeAtLeast(s.centreGroups, static_cast<std::size_t>(groups));
    int centreCount = 0;
    double maximum = 0.0;
    int candidate = argMax(potential, s.representative.data(), groups, maximum);
    const double reference = maximum;  // >= 1: every point's own kernel is 1
    while (maximum > 0.0) {
        const double ratio = maximum / reference;
        bool accept = false;
        if (ratio > shape.accept) {
            accept = true;
        } else if (ratio > shape.reject) {
            double best = kInf;
            for (int c = 0; c < centreCount; ++c) {
                const int centre = s.centreGroups[static_cast<std::size_t>(c)];
                double q = 0.0;
                for (int d = 0; d < geometry.dims; ++d) {
                    const double* column = data + static_cast<std::ptrdiff_t>(d) * groupStride;
                    const double t =
                        (column[candidate] - column[centre]) * geometry.inverseRadius[d];
                    q += t * t;
                }
                for (int e = 0; e < geometry.exactCount; ++e) {
                    const double* column =
                        data + static_cast<std::ptrdiff_t>(geometry.exactDims[e]) * groupStride;
                    if (column[candidate] != column[centre]) {
                        q = kInf;
                    }
                }
                best = std::min(best, q);
            }
            accept = ratio + std::sqrt(best) >= 1.0;
        } else {
            break;
        }
        if (accept) {
            centres.push_back(s.representative[static_cast<std::size_t>(candidate)]);
            s.centreGroups[static_cast<std::size_t>(centreCount)] = candidate;
            ++centreCount;
            if (accepted != nullptr) {
                accepted->push_back(maximum);
            }
            revisePotentials<StaticDims>(data, groups, groupStride, geometry, candidate, maximum,
                                         potential);
        } else {
            // Each coincident row would be rejected in turn: all of them go at once.
            potential[candidate] = 0.0;
        }
        candidate = argMax(potential, s.representative.data(), groups, maximum);
    }
}

}  // namespace

void clusterColumns(const double* columns, int n, int stride, const ClusterGeometry& geometry,
                    const ClusterShape& shape, ClusterScratch& scratch, std::vector<int>& centres,
                    std::vector<double>* accepted) {
    switch (geometry.dims) {
        case 2:
            clusterImpl<2>(columns, n, stride, geometry, shape, scratch, centres, accepted);
            break;
        case 17:
            clusterImpl<17>(columns, n, stride, geometry, shape, scratch, centres, accepted);
            break;
        default:
            clusterImpl<-1>(columns, n, stride, geometry, shape, scratch, centres, accepted);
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

    detail::ClusterScratch scratch;
    SubclustResult result;
    result.centreRows.reserve(static_cast<std::size_t>(n));
    detail::clusterColumns(columns.data(), n, stride, geometry, options.shape, scratch,
                           result.centreRows, &result.acceptedPotentials);
    result.initialPotentials.resize(n);
    result.finalPotentials.resize(n);
    for (int i = 0; i < n; ++i) {
        const int group = scratch.groupOf[static_cast<std::size_t>(i)];
        result.initialPotentials[i] = scratch.initial[static_cast<std::size_t>(group)];
        result.finalPotentials[i] = scratch.potential[static_cast<std::size_t>(group)];
    }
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
