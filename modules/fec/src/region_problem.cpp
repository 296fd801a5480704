#include "facemap/fec/region_problem.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/fec/analysis.hpp"
#include "kernel.hpp"
#include "problem_data.hpp"
#include "subclust_core.hpp"

namespace fm::fec {
namespace detail {

// Scratch of one direction's run; sized on first use, reused afterwards.
struct DirectionBuffers {
    std::vector<double> weighted;        // (Sa + Sb) x 17 row-major: the v_i of both faces
    std::vector<double> clusterColumns;  // 17 x padded S of the clustered face
    std::vector<int> centres;            // rows of the clustered face
    std::vector<double> centreValues;    // C x 17
    std::vector<double> distance;        // (Sa + Sb) x C
    std::vector<double> weightsA;        // W_a, Sa x C
    std::vector<double> weightsB;        // W_b, Sb x C
    std::vector<double> dynamicA;        // Ea x stride: WDYNa, direction block then distance
    std::vector<double> dynamicB;        // Eb x stride
    std::vector<double> massDirectionA;  // sum of the direction block, per expression
    std::vector<double> massTotalA;      // sum of every entry
    std::vector<double> massDirectionB;
    std::vector<double> columnMassA;  // Ea x 11: the sum of each WDYN column
    std::vector<double> columnMassB;  // Eb x 11
    std::vector<unsigned> maskA;      // non-zero WDYN columns, per expression
    std::vector<unsigned> maskB;
    std::vector<double> massByColumnB;  // 11 x padded Eb: columnMassB transposed
    std::vector<double> bound;          // lower bounds of the rows of one EPTS
    std::vector<double> pointColumns;   // EPTS: A column then M column, padded
    std::vector<double> added;          // A_added per row
    std::vector<unsigned char> passed;
    std::vector<int> pointCentres;
    std::vector<int> rows;      // EPTS rows computed at once
    std::vector<int> deferred;  // EPTS rows that surely fail, computed only if needed
    std::vector<int> cluster;   // dynamic cluster of each EPTS row
    ClusterScratch clusterScratch;
};

struct WorkspaceBuffers {
    DirectionBuffers direction;
    std::vector<int> forwardTable;
    std::vector<int> backwardTable;
    std::vector<unsigned char> needed;
};

namespace {

constexpr int kMovementOffset = kStaticFunctions;

template <typename T>
void sizeTo(std::vector<T>& buffer, std::size_t size) {
    if (buffer.size() < size) {
        buffer.resize(size);
    }
}

std::string faceLabel(const ExpressionSet& set, const char* role) {
    return set.faceName.empty() ? std::string(role) + " face" : "face '" + set.faceName + "'";
}

FaceData buildFace(const ExpressionSet& set, const Region& region, const NoiseOptions& noise,
                   const MappingOptions& options, const char* role) {
    const std::string face = faceLabel(set, role);
    const std::string origin = set.faceName.empty() ? std::string(role) : set.faceName;
    set.validate(origin);
    const int vertexTotal = set.vertexCount();
    const std::string regionText = "region '" + region.name + "' of " + face;
    if (region.vertices.empty()) {
        throw Error::atField(origin, "regions/" + region.name, regionText + " has no vertices");
    }
    for (int id : region.vertices) {
        if (id < 0 || id >= vertexTotal) {
            throw Error::atField(origin, "regions/" + region.name + "/vertices",
                                 regionText + " names vertex " + std::to_string(id) +
                                     ", but the face has " + std::to_string(vertexTotal) +
                                     " vertices");
        }
    }
    if (set.size() == 0) {
        throw Error::atField(origin, "expressions", face + " has no expressions");
    }
    std::vector<int> labelled = region.vertices;
    std::sort(labelled.begin(), labelled.end());
    labelled.erase(std::unique(labelled.begin(), labelled.end()), labelled.end());

    const Positions& neutral = set.neutral;
    auto planar = [&](const Expression& e, int v) {
        return std::hypot(e.positions(v, 0) - neutral(v, 0), e.positions(v, 1) - neutral(v, 1));
    };

    // Noise threshold tau (§1), per face and region.
    double largest = 0.0;
    for (const Expression& e : set.expressions) {
        for (int v : labelled) {
            largest = std::max(largest, planar(e, v));
        }
    }
    const Eigen::Vector3d low = neutral.colwise().minCoeff();
    const Eigen::Vector3d high = neutral.colwise().maxCoeff();
    const double floor = noise.absoluteFloor > 0.0
                             ? noise.absoluteFloor
                             : noise.floorRelativeToDiagonal * (high - low).norm();
    const double tau = std::max({noise.relative * largest, floor, set.measurementNoise});

    // Active vertices, in a canonical order (neutral position, then id) so that renumbering
    // a face's vertices changes nothing, not even the order of floating-point sums.
    std::vector<int> active;
    for (int v : labelled) {
        for (const Expression& e : set.expressions) {
            if (planar(e, v) > tau) {
                active.push_back(v);
                break;
            }
        }
    }
    if (active.empty()) {
        std::ostringstream message;
        message << "no vertex of " << regionText << " moves more than the noise threshold " << tau
                << " (2D) in any of its " << set.size() << " expressions";
        throw Error::atField(origin, "regions/" + region.name, message.str());
    }
    std::sort(active.begin(), active.end(), [&](int p, int q) {
        for (int k = 0; k < 3; ++k) {
            if (neutral(p, k) != neutral(q, k)) {
                return neutral(p, k) < neutral(q, k);
            }
        }
        return p < q;
    });

    FaceData data;
    data.summary.faceName = set.faceName;
    data.summary.regionName = region.name;
    data.summary.labelledVertices = static_cast<int>(labelled.size());
    data.summary.activeVertices = active;
    data.summary.noiseThreshold = tau;
    data.parameterNames = set.parameterNames;
    for (int e = 0; e < set.size(); ++e) {
        const Expression& expression = set.expressions[static_cast<std::size_t>(e)];
        for (int v : active) {
            if (planar(expression, v) > tau) {
                data.summary.expressions.push_back(e);
                data.summary.expressionLabels.push_back(set.label(e));
                data.parameters.push_back(expression.parameters);
                break;
            }
        }
    }
    const int S = static_cast<int>(active.size());
    const int E = static_cast<int>(data.summary.expressions.size());
    data.vertexCount = S;
    data.expressionCount = E;

    // Largest 2D displacement per vertex and over the region, over the list.
    std::vector<double> vertexMax(static_cast<std::size_t>(S), 0.0);
    double regionMax = 0.0;
    for (int j = 0; j < E; ++j) {
        const Expression& e = set.expressions[static_cast<std::size_t>(
            data.summary.expressions[static_cast<std::size_t>(j)])];
        for (int i = 0; i < S; ++i) {
            const double m = planar(e, active[static_cast<std::size_t>(i)]);
            vertexMax[static_cast<std::size_t>(i)] =
                std::max(vertexMax[static_cast<std::size_t>(i)], m);
            regionMax = std::max(regionMax, m);
        }
    }

    // Static memberships on positions normalised over the active vertices.
    double minX = neutral(active[0], 0);
    double maxX = minX;
    double minY = neutral(active[0], 1);
    double maxY = minY;
    for (int v : active) {
        minX = std::min(minX, neutral(v, 0));
        maxX = std::max(maxX, neutral(v, 0));
        minY = std::min(minY, neutral(v, 1));
        maxY = std::max(maxY, neutral(v, 1));
    }
    data.descriptors.assign(static_cast<std::size_t>(S) * kMembershipFunctions, 0.0);
    for (int i = 0; i < S; ++i) {
        const int v = active[static_cast<std::size_t>(i)];
        const double u = quantiseUnit(normaliseToUnitRange(neutral(v, 0), minX, maxX));
        const double w = quantiseUnit(normaliseToUnitRange(neutral(v, 1), minY, maxY));
        staticMemberships(
            u, w, options.memberships,
            data.descriptors.data() + static_cast<std::ptrdiff_t>(i) * kMembershipFunctions);
    }

    // Movement memberships of every listed expression; their union (max) completes s_i.
    data.movement.assign(static_cast<std::size_t>(E) * S * kMovementFunctions, 0.0);
    data.nonZeroStart.push_back(0);
    for (int j = 0; j < E; ++j) {
        const Expression& e = set.expressions[static_cast<std::size_t>(
            data.summary.expressions[static_cast<std::size_t>(j)])];
        for (int i = 0; i < S; ++i) {
            const int v = active[static_cast<std::size_t>(i)];
            const double dx = e.positions(v, 0) - neutral(v, 0);
            const double dy = e.positions(v, 1) - neutral(v, 1);
            const double magnitude = std::hypot(dx, dy);
            const double scale = options.distanceNormalisation == DistanceNormalisation::Vertex
                                     ? vertexMax[static_cast<std::size_t>(i)]
                                     : regionMax;
            double* out = data.movement.data() +
                          (static_cast<std::ptrdiff_t>(j) * S + i) * kMovementFunctions;
            movementMemberships(dx, dy, quantiseUnit(magnitude / scale), magnitude > tau,
                                options.memberships, out);
            double* s =
                data.descriptors.data() + static_cast<std::ptrdiff_t>(i) * kMembershipFunctions;
            for (int k = 0; k < kMovementFunctions; ++k) {
                s[kMovementOffset + k] = std::max(s[kMovementOffset + k], out[k]);
                if (out[k] != 0.0) {
                    data.nonZeroVertex.push_back(i);
                    data.nonZeroColumn.push_back(k);
                    data.nonZeroValue.push_back(out[k]);
                }
            }
        }
        data.nonZeroStart.push_back(static_cast<int>(data.nonZeroValue.size()));
    }
    return data;
}

void buildReconstructionErrors(ProblemData& data, const ExpressionSet& source) {
    const FaceData& face = data.source;
    const int S = face.vertexCount;
    const int E = face.expressionCount;
    data.sourceDisplacement.assign(static_cast<std::size_t>(E) * S * 3, 0.0);
    data.sourceMaxDisplacement.assign(static_cast<std::size_t>(S), 0.0);
    for (int j = 0; j < E; ++j) {
        const Expression& e = source.expressions[static_cast<std::size_t>(
            face.summary.expressions[static_cast<std::size_t>(j)])];
        for (int i = 0; i < S; ++i) {
            const int v = face.summary.activeVertices[static_cast<std::size_t>(i)];
            double* d =
                data.sourceDisplacement.data() + (static_cast<std::ptrdiff_t>(j) * S + i) * 3;
            for (int k = 0; k < 3; ++k) {
                d[k] = e.positions(v, k) - source.neutral(v, k);
            }
            data.sourceMaxDisplacement[static_cast<std::size_t>(i)] =
                std::max(data.sourceMaxDisplacement[static_cast<std::size_t>(i)],
                         std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
        }
    }
    data.reconstructionError.assign(static_cast<std::size_t>(E) * E, 0.0);
    data.neutralError.assign(static_cast<std::size_t>(E), 0.0);
    for (int j = 0; j < E; ++j) {
        for (int k = 0; k < E; ++k) {
            double sum = 0.0;
            for (int i = 0; i < S; ++i) {
                const double* o =
                    data.sourceDisplacement.data() + (static_cast<std::ptrdiff_t>(j) * S + i) * 3;
                const double* r =
                    data.sourceDisplacement.data() + (static_cast<std::ptrdiff_t>(k) * S + i) * 3;
                const double dx = r[0] - o[0];
                const double dy = r[1] - o[1];
                const double dz = r[2] - o[2];
                sum += std::sqrt(dx * dx + dy * dy + dz * dz) /
                       data.sourceMaxDisplacement[static_cast<std::size_t>(i)];
            }
            data.reconstructionError[static_cast<std::size_t>(j) * E + k] = sum;
        }
        double sum = 0.0;
        for (int i = 0; i < S; ++i) {
            const double* o =
                data.sourceDisplacement.data() + (static_cast<std::ptrdiff_t>(j) * S + i) * 3;
            sum += std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) /
                   data.sourceMaxDisplacement[static_cast<std::size_t>(i)];
        }
        data.neutralError[static_cast<std::size_t>(j)] = sum;
    }
}

// Rounds up to whole Double4 lanes.
inline int padded(int n) {
    return paddedCount(n);
}

struct Geometry {
    double inverse[kMembershipFunctions];
    double inverseSquash[kMembershipFunctions];
    int exact[kMembershipFunctions];
    ClusterGeometry view;
};

// The geometry of a scalar radius (negative evaluated as 0, §7).
void scalarGeometry(Geometry& g, int dims, double radius, double squash) {
    const double r = radius > 0.0 ? radius : 0.0;
    const double ir = 1.0 / r;
    const double irs = 1.0 / (squash * r);
    const bool exact = r == 0.0 || !std::isfinite(ir) || !std::isfinite(irs);
    for (int k = 0; k < dims; ++k) {
        g.inverse[k] = exact ? 0.0 : ir;
        g.inverseSquash[k] = exact ? 0.0 : irs;
        g.exact[k] = k;
    }
    g.view.dims = dims;
    g.view.inverseRadius = g.inverse;
    g.view.inverseSquashRadius = g.inverseSquash;
    g.view.exactDims = g.exact;
    g.view.exactCount = exact ? dims : 0;
}

// Lexicographic (first, second, index) comparison: is row p before row q?
inline bool before(double p1, double p2, int p, double q1, double q2, int q) {
    if (p1 != q1) {
        return p1 < q1;
    }
    if (p2 != q2) {
        return p2 < q2;
    }
    return p < q;
}

struct DirectionContext {
    const ProblemData& data;
    const FaceData& a;  // the direction's source
    const FaceData& b;  // the direction's target
    const DirectionParameters& parameters;
};

}  // namespace

// W rows have `stride` >= C entries; the padding is set to 0.
void computeStaticWeights(const double* weighted, int Sa, int Sb, int dims, const double* centres,
                          int C, int stride, double* distance, double* weightsA, double* weightsB) {
    const int rows = Sa + Sb;
    // Distances of every row of both faces to every centre; min/max per centre over all
    // rows, so a face far from a centre does not get a full-weight vertex for it.
    for (int i = 0; i < rows; ++i) {
        const double* v = weighted + static_cast<std::ptrdiff_t>(i) * dims;
        for (int c = 0; c < C; ++c) {
            const double* centre = centres + static_cast<std::ptrdiff_t>(c) * dims;
            double q = 0.0;
            for (int k = 0; k < dims; ++k) {
                const double t = v[k] - centre[k];
                q += t * t;
            }
            distance[static_cast<std::ptrdiff_t>(i) * C + c] = std::sqrt(q);
        }
    }
    for (int c = 0; c < C; ++c) {
        double low = distance[c];
        double high = low;
        for (int i = 1; i < rows; ++i) {
            const double d = distance[static_cast<std::ptrdiff_t>(i) * C + c];
            low = std::min(low, d);
            high = std::max(high, d);
        }
        const double range = high - low;
        double sumA = 0.0;
        double sumB = 0.0;
        for (int i = 0; i < rows; ++i) {
            double l = 1.0;
            if (range > 0.0) {
                const double t =
                    1.0 - (distance[static_cast<std::ptrdiff_t>(i) * C + c] - low) / range;
                const double t2 = t * t;
                l = t2 * t2;
            }
            if (i < Sa) {
                weightsA[static_cast<std::ptrdiff_t>(i) * stride + c] = l;
                sumA += l;
            } else {
                weightsB[static_cast<std::ptrdiff_t>(i - Sa) * stride + c] = l;
                sumB += l;
            }
        }
        // Column-normalise within each face; a column that sums to 0 becomes uniform.
        for (int i = 0; i < Sa; ++i) {
            double& x = weightsA[static_cast<std::ptrdiff_t>(i) * stride + c];
            x = sumA > 0.0 ? x / sumA : 1.0 / Sa;
        }
        for (int i = 0; i < Sb; ++i) {
            double& x = weightsB[static_cast<std::ptrdiff_t>(i) * stride + c];
            x = sumB > 0.0 ? x / sumB : 1.0 / Sb;
        }
    }
    for (int c = C; c < stride; ++c) {
        for (int i = 0; i < Sa; ++i) {
            weightsA[static_cast<std::ptrdiff_t>(i) * stride + c] = 0.0;
        }
        for (int i = 0; i < Sb; ++i) {
            weightsB[static_cast<std::ptrdiff_t>(i) * stride + c] = 0.0;
        }
    }
}

namespace {

// §3: weights, static clustering, W_a and W_b. Returns C.
int staticAnalysis(const DirectionContext& ctx, DirectionBuffers& buf,
                   DirectionExplanation* explain) {
    const int Sa = ctx.a.vertexCount;
    const int Sb = ctx.b.vertexCount;
    const int rows = Sa + Sb;
    const std::array<double, kMembershipFunctions> w = ctx.parameters.expandedWeights();
    sizeTo(buf.weighted, static_cast<std::size_t>(rows) * kMembershipFunctions);
    for (int i = 0; i < rows; ++i) {
        const double* s = i < Sa ? ctx.a.descriptors.data() +
                                       static_cast<std::ptrdiff_t>(i) * kMembershipFunctions
                                 : ctx.b.descriptors.data() +
                                       static_cast<std::ptrdiff_t>(i - Sa) * kMembershipFunctions;
        double* v = buf.weighted.data() + static_cast<std::ptrdiff_t>(i) * kMembershipFunctions;
        for (int k = 0; k < kMembershipFunctions; ++k) {
            v[k] = s[k] * w[static_cast<std::size_t>(k)];
        }
    }
    // Cluster the face with more active vertices, the target's when equal.
    const bool clusterTarget = Sb >= Sa;
    const int first = clusterTarget ? Sa : 0;
    const int n = clusterTarget ? Sb : Sa;
    const int stride = padded(n);
    sizeTo(buf.clusterColumns, static_cast<std::size_t>(stride) * kMembershipFunctions);
    for (int k = 0; k < kMembershipFunctions; ++k) {
        double* column = buf.clusterColumns.data() + static_cast<std::ptrdiff_t>(k) * stride;
        for (int i = 0; i < n; ++i) {
            column[i] = buf.weighted[static_cast<std::size_t>(first + i) * kMembershipFunctions +
                                     static_cast<std::size_t>(k)];
        }
        for (int i = n; i < stride; ++i) {
            column[i] = 0.0;
        }
    }
    Geometry geometry;
    scalarGeometry(geometry, kMembershipFunctions, ctx.parameters.staticRadius,
                   ctx.data.options.clustering.squash);
    if (buf.centres.capacity() < static_cast<std::size_t>(n)) {
        buf.centres.reserve(static_cast<std::size_t>(n));
    }
    clusterColumns(buf.clusterColumns.data(), n, stride, geometry.view, ctx.data.options.clustering,
                   buf.clusterScratch, buf.centres);
    const int C = static_cast<int>(buf.centres.size());

    sizeTo(buf.centreValues, static_cast<std::size_t>(C) * kMembershipFunctions);
    for (int c = 0; c < C; ++c) {
        std::copy_n(
            buf.weighted.data() +
                static_cast<std::ptrdiff_t>(first + buf.centres[static_cast<std::size_t>(c)]) *
                    kMembershipFunctions,
            kMembershipFunctions,
            buf.centreValues.data() + static_cast<std::ptrdiff_t>(c) * kMembershipFunctions);
    }
    sizeTo(buf.distance, static_cast<std::size_t>(rows) * C);
    const int Cp = padded(C);
    sizeTo(buf.weightsA, static_cast<std::size_t>(Sa) * Cp);
    sizeTo(buf.weightsB, static_cast<std::size_t>(Sb) * Cp);
    computeStaticWeights(buf.weighted.data(), Sa, Sb, kMembershipFunctions, buf.centreValues.data(),
                         C, Cp, buf.distance.data(), buf.weightsA.data(), buf.weightsB.data());
    if (explain != nullptr) {
        explain->sourceDescriptors =
            Eigen::Map<const RowMatrix>(ctx.a.descriptors.data(), Sa, kMembershipFunctions);
        explain->targetDescriptors =
            Eigen::Map<const RowMatrix>(ctx.b.descriptors.data(), Sb, kMembershipFunctions);
        explain->clusteredTarget = clusterTarget;
        explain->centreRows.assign(buf.centres.begin(), buf.centres.end());
        explain->centres.resize(C, kMembershipFunctions);
        for (int c = 0; c < C; ++c) {
            for (int k = 0; k < kMembershipFunctions; ++k) {
                explain->centres(c, k) =
                    buf.weighted[static_cast<std::size_t>(
                                     first + buf.centres[static_cast<std::size_t>(c)]) *
                                     kMembershipFunctions +
                                 static_cast<std::size_t>(k)];
            }
        }
        using Strided = Eigen::Map<const RowMatrix, 0, Eigen::OuterStride<>>;
        explain->sourceWeights = Strided(buf.weightsA.data(), Sa, C, Eigen::OuterStride<>(Cp));
        explain->targetWeights = Strided(buf.weightsB.data(), Sb, C, Eigen::OuterStride<>(Cp));
    }
    return C;
}

// Layout of WDYN_e: 11 columns (8 directions, 3 distances) of C entries each, every column
// padded with zeros to whole lanes: entry (k, c) at k * Cp + c.
struct DynamicLayout {
    int C = 0;
    int Cp = 0;
    int stride = 0;  // 11 * Cp
};

DynamicLayout dynamicLayout(int C) {
    DynamicLayout layout;
    layout.C = C;
    layout.Cp = padded(C);
    layout.stride = kMovementFunctions * layout.Cp;
    return layout;
}

constexpr unsigned kDirectionMask = (1u << kDirectionFunctions) - 1u;
constexpr unsigned kDistanceMask = ((1u << kMovementFunctions) - 1u) & ~kDirectionMask;

// WDYN_e = W^T DYN_e (§4 steps 1-2) from the sparse memberships, with the sum of each column
// (`columnMass`, 11) and the set of non-zero columns (returned). Every entry is >= 0, so a
// column is non-zero exactly when its sum is.
FACEMAP_HOT unsigned weightedDynamics(const FaceData& face, const double* weights,
                                      const DynamicLayout& layout, int expression, double* out,
                                      double* columnMass) {
    const int Cp = layout.Cp;
    std::fill(out, out + layout.stride, 0.0);
    const int begin = face.nonZeroStart[static_cast<std::size_t>(expression)];
    const int end = face.nonZeroStart[static_cast<std::size_t>(expression) + 1];
    for (int z = begin; z < end; ++z) {
        const double value = face.nonZeroValue[static_cast<std::size_t>(z)];
        const double* w =
            weights +
            static_cast<std::ptrdiff_t>(face.nonZeroVertex[static_cast<std::size_t>(z)]) * Cp;
        double* column = out + face.nonZeroColumn[static_cast<std::size_t>(z)] * Cp;
        for (int c = 0; c < Cp; c += 4) {
            store4(column + c, load4(column + c) + load4(w + c) * value);
        }
    }
    unsigned mask = 0;
    for (int k = 0; k < kMovementFunctions; ++k) {
        Double4 sum = broadcast4(0.0);
        for (int c = 0; c < Cp; c += 4) {
            sum += load4(out + k * Cp + c);
        }
        columnMass[k] = horizontalSum(sum);
        if (columnMass[k] > 0.0) {
            mask |= 1u << k;
        }
    }
    return mask;
}

// Sum of the given columns' masses, in column order.
double massOf(const double* columnMass, unsigned columns) {
    double sum = 0.0;
    for (unsigned bits = columns; bits != 0; bits &= bits - 1) {
        sum += columnMass[__builtin_ctz(bits)];
    }
    return sum;
}

// ERR = WDYNb - WDYNa for one source expression against the listed target expressions: the
// sum of |ERR| over the direction columns (`direction`) and over the distance columns
// (`distance`), and the sum of max(0, sign * ERR) over the direction columns (`added`; sign
// +1 for AddedMovement::TargetAdds, -1 for the literal formula), none divided by C. Entries of the
// columns both sides move accumulate lane by lane (entry (k, c) in lane c mod 4), in column order;
// a column only one side moves contributes that side's mass
// (|x - 0| = x), added after the lanes. Runs of consecutive shared columns are one loop.
FACEMAP_HOT void errorRows(const double* a, const double* massA, unsigned maskA,
                           const double* dynamicB, const double* massesB, const unsigned* masksB,
                           const int* rows, int count, int stride, int Cp, double addedSign,
                           double* direction, double* distance, double* added) {
    const Double4 half = broadcast4(0.5);
    const Double4 sign = broadcast4(addedSign);
    const bool targetAdds = addedSign > 0.0;
    for (int r = 0; r < count; ++r) {
        const int eb = rows[r];
        const double* b = dynamicB + static_cast<std::ptrdiff_t>(eb) * stride;
        const double* massB = massesB + static_cast<std::ptrdiff_t>(eb) * kMovementFunctions;
        const unsigned maskB = masksB[eb];
        const unsigned shared = maskA & maskB;
        Double4 absoluteDirection = broadcast4(0.0);
        Double4 positive = broadcast4(0.0);
        Double4 absoluteDistance = broadcast4(0.0);
        // Direction columns 0..7.
        for (unsigned bits = shared & kDirectionMask; bits != 0;) {
            const int first = __builtin_ctz(bits);
            const int last = first + __builtin_ctz(~(bits >> first));  // one past the run
            for (int j = first * Cp; j < last * Cp; j += 4) {
                const Double4 d = load4(b + j) - load4(a + j);
                const Double4 m = absolute4(d);
                absoluteDirection += m;
                positive += (m + sign * d) * half;  // max(0, sign * d), exactly
            }
            bits &= ~((1u << last) - 1u);
        }
        for (unsigned bits = shared & kDistanceMask; bits != 0;) {
            const int first = __builtin_ctz(bits);
            const int last = first + __builtin_ctz(~(bits >> first));
            for (int j = first * Cp; j < last * Cp; j += 4) {
                absoluteDistance += absolute4(load4(b + j) - load4(a + j));
            }
            bits &= ~((1u << last) - 1u);
        }
        double sumDirection = horizontalSum(absoluteDirection);
        double sumAdded = horizontalSum(positive);
        double sumDistance = horizontalSum(absoluteDistance);
        for (unsigned bits = (maskA ^ maskB); bits != 0; bits &= bits - 1) {
            const int k = __builtin_ctz(bits);
            const bool isDirection = ((1u << k) & kDirectionMask) != 0;
            const bool fromA = (maskA & (1u << k)) != 0;
            const double mass = fromA ? massA[k] : massB[k];
            (isDirection ? sumDirection : sumDistance) += mass;
            if (isDirection && fromA != targetAdds) {
                sumAdded += mass;
            }
        }
        direction[eb] = sumDirection;
        distance[eb] = sumDistance;
        added[eb] = sumAdded;
    }
}

// A lower bound of every row's sums from the column masses alone (the triangle inequality
// per column: sum_c |b - a| >= |sum_c b - sum_c a|, and the same for the positive part): for
// the angle criterion of A_added, for the neutral one of A + M (both not divided by C).
// `massesB` holds column k of every target expression at k * stride.
FACEMAP_HOT void lowerBounds(const double* massA, const double* massesB, int Nb, int stride,
                             bool angle, double addedSign, double* bound) {
    const Double4 half = broadcast4(0.5);
    const Double4 sign = broadcast4(addedSign);
    for (int eb = 0; eb < Nb; eb += 4) {
        Double4 sum = broadcast4(0.0);
        Double4 added = broadcast4(0.0);
        for (int k = 0; k < kDirectionFunctions; ++k) {
            const Double4 d = load4(massesB + k * stride + eb) - massA[k];
            const Double4 m = absolute4(d);
            sum += m;
            added += (m + sign * d) * half;
        }
        for (int k = kDirectionFunctions; k < kMovementFunctions; ++k) {
            sum += absolute4(load4(massesB + k * stride + eb) - massA[k]);
        }
        store4(bound + eb, angle ? added : sum);
    }
}

// §4 steps 3-7 for one source expression: returns the chosen target row or -1.
int selectTarget(const DirectionContext& ctx, const DynamicLayout& layout, DirectionBuffers& buf,
                 int ea, DirectionExplanation::Selection* explain) {
    const int Nb = ctx.b.expressionCount;
    const double Cd = static_cast<double>(layout.C);
    const double* rowA = buf.dynamicA.data() + static_cast<std::ptrdiff_t>(ea) * layout.stride;
    const double* columnMassA =
        buf.columnMassA.data() + static_cast<std::ptrdiff_t>(ea) * kMovementFunctions;
    const unsigned maskA = buf.maskA[static_cast<std::size_t>(ea)];
    const double massA = buf.massDirectionA[static_cast<std::size_t>(ea)];
    const double neutralBound = buf.massTotalA[static_cast<std::size_t>(ea)] / Cd;
    const bool angle = ctx.data.criterion == RejectionCriterion::Angle;
    const double theta = ctx.data.options.angleThreshold;
    const double addedSign =
        ctx.data.options.addedMovement == AddedMovement::TargetAdds ? 1.0 : -1.0;
    const int stride = padded(Nb);
    sizeTo(buf.pointColumns, static_cast<std::size_t>(2 * stride));
    sizeTo(buf.added, static_cast<std::size_t>(Nb));
    sizeTo(buf.passed, static_cast<std::size_t>(Nb));
    double* columnA = buf.pointColumns.data();
    double* columnM = columnA + stride;
    int passing = 0;
    int bestA = -1;  // lowest (A, M, row) among passing rows
    int bestM = -1;  // lowest (M, A, row) among passing rows
    // Rows that surely fail are computed only if the clustering turns out to need them.
    sizeTo(buf.rows, static_cast<std::size_t>(Nb));
    sizeTo(buf.deferred, static_cast<std::size_t>(Nb));
    int computed = 0;
    int deferred = 0;
    const double* massesB = buf.columnMassB.data();
    sizeTo(buf.bound, static_cast<std::size_t>(stride));
    if (explain == nullptr) {
        lowerBounds(columnMassA, buf.massByColumnB.data(), Nb, stride, angle, addedSign,
                    buf.bound.data());
    }
    // A margin keeps rows whose exact sums could round to the other side of the threshold
    // for the exact computation, so deferring never changes a decision.
    constexpr double kMargin = 1e-9;
    for (int eb = 0; eb < Nb; ++eb) {
        // angle fails when A_added > threshold; neutral when A + M >= threshold.
        const double threshold =
            angle ? theta * std::max(massA, buf.massDirectionB[static_cast<std::size_t>(eb)])
                  : buf.massTotalA[static_cast<std::size_t>(ea)];
        if (explain == nullptr && buf.bound[static_cast<std::size_t>(eb)] * (1.0 - kMargin) >
                                      threshold * (1.0 + kMargin)) {
            buf.deferred[static_cast<std::size_t>(deferred++)] = eb;
            buf.passed[static_cast<std::size_t>(eb)] = 0;
        } else {
            buf.rows[static_cast<std::size_t>(computed++)] = eb;
        }
    }
    errorRows(rowA, columnMassA, maskA, buf.dynamicB.data(), massesB, buf.maskB.data(),
              buf.rows.data(), computed, layout.stride, layout.Cp, addedSign, columnA, columnM,
              buf.added.data());
    for (int r = 0; r < computed; ++r) {
        const int eb = buf.rows[static_cast<std::size_t>(r)];
        const double A = columnA[eb] / Cd;
        const double M = columnM[eb] / Cd;
        columnA[eb] = A;
        columnM[eb] = M;
        const double addedMovement = buf.added[static_cast<std::size_t>(eb)];
        bool pass = false;
        if (angle) {
            const double massB = buf.massDirectionB[static_cast<std::size_t>(eb)];
            pass = !(addedMovement > theta * std::max(massA, massB));
        } else {
            pass = A + M < neutralBound;
        }
        buf.passed[static_cast<std::size_t>(eb)] = pass ? 1 : 0;
        if (pass) {
            ++passing;
            if (bestA < 0 || before(A, M, eb, columnA[bestA], columnM[bestA], bestA)) {
                bestA = eb;
            }
            if (bestM < 0 || before(M, A, eb, columnM[bestM], columnA[bestM], bestM)) {
                bestM = eb;
            }
        }
    }
    for (int eb = Nb; eb < stride; ++eb) {
        columnA[eb] = 0.0;
        columnM[eb] = 0.0;
    }
    if (explain != nullptr) {
        explain->errorPoints.resize(Nb, 2);
        explain->addedMovement.resize(Nb);
        explain->rejectionBound.resize(Nb);
        explain->passed.assign(static_cast<std::size_t>(Nb), false);
        for (int eb = 0; eb < Nb; ++eb) {
            explain->errorPoints(eb, 0) = columnA[eb];
            explain->errorPoints(eb, 1) = columnM[eb];
            explain->addedMovement[eb] = buf.added[static_cast<std::size_t>(eb)];
            explain->rejectionBound[eb] =
                angle ? theta * std::max(massA, buf.massDirectionB[static_cast<std::size_t>(eb)])
                      : neutralBound;
            explain->passed[static_cast<std::size_t>(eb)] =
                buf.passed[static_cast<std::size_t>(eb)] != 0;
        }
        explain->cluster.assign(static_cast<std::size_t>(Nb), -1);
        explain->centreRows.clear();
        explain->chosenRow = -1;
    }
    if (passing == 0) {
        return -1;
    }
    if (explain == nullptr) {
        // Without clustering when the answer cannot depend on it: the row first by (A, M)
        // is also first by (M, A) and no other passing row has its exact (A, M). Its cluster
        // then has the best score, and within it nothing has a lower M.
        if (passing == 1) {
            return bestA;
        }
        if (bestA == bestM) {
            bool tie = false;
            for (int eb = 0; eb < Nb && !tie; ++eb) {
                tie = eb != bestA && buf.passed[static_cast<std::size_t>(eb)] != 0 &&
                      columnA[eb] == columnA[bestA] && columnM[eb] == columnM[bestA];
            }
            if (!tie) {
                return bestA;
            }
        }
    }

    // The clustering sees every row: compute the deferred ones now.
    errorRows(rowA, columnMassA, maskA, buf.dynamicB.data(), massesB, buf.maskB.data(),
              buf.deferred.data(), deferred, layout.stride, layout.Cp, addedSign, columnA, columnM,
              buf.added.data());
    for (int r = 0; r < deferred; ++r) {
        const int eb = buf.deferred[static_cast<std::size_t>(r)];
        columnA[eb] /= Cd;
        columnM[eb] /= Cd;
    }
    // Subtractive clustering of the rows of EPTS (bounds none, radius r_d).
    Geometry geometry;
    scalarGeometry(geometry, 2, ctx.parameters.dynamicRadius, ctx.data.options.clustering.squash);
    if (buf.pointCentres.capacity() < static_cast<std::size_t>(Nb)) {
        buf.pointCentres.reserve(static_cast<std::size_t>(Nb));
    }
    clusterColumns(buf.pointColumns.data(), Nb, stride, geometry.view, ctx.data.options.clustering,
                   buf.clusterScratch, buf.pointCentres);
    const int centres = static_cast<int>(buf.pointCentres.size());
    auto nearest = [&](int row) {
        int best = 0;
        double bestDistance = 0.0;
        for (int c = 0; c < centres; ++c) {
            const int centre = buf.pointCentres[static_cast<std::size_t>(c)];
            const double dA = columnA[row] - columnA[centre];
            const double dM = columnM[row] - columnM[centre];
            const double distance = dA * dA + dM * dM;
            if (c == 0 || distance < bestDistance) {
                best = c;
                bestDistance = distance;
            }
        }
        return best;
    };
    // Score each surviving cluster by its best passing member (A, then M); the best cluster
    // wins (ties: lower centre index); in it, the passing member of lowest (M, A, row).
    int bestCluster = -1;
    int bestClusterRow = -1;
    sizeTo(buf.cluster, static_cast<std::size_t>(Nb));
    int* clusterOf = buf.cluster.data();
    for (int eb = 0; eb < Nb; ++eb) {
        if (buf.passed[static_cast<std::size_t>(eb)] == 0) {
            if (explain != nullptr) {
                explain->cluster[static_cast<std::size_t>(eb)] = nearest(eb);
            }
            continue;
        }
        const int cluster = nearest(eb);
        clusterOf[eb] = cluster;
        if (explain != nullptr) {
            explain->cluster[static_cast<std::size_t>(eb)] = cluster;
        }
        if (bestCluster < 0) {
            bestCluster = cluster;
            bestClusterRow = eb;
            continue;
        }
        const double a1 = columnA[eb];
        const double m1 = columnM[eb];
        const double a0 = columnA[bestClusterRow];
        const double m0 = columnM[bestClusterRow];
        if (a1 < a0 || (a1 == a0 && (m1 < m0 || (m1 == m0 && cluster < bestCluster)))) {
            bestCluster = cluster;
            bestClusterRow = eb;
        }
    }
    int chosen = -1;
    for (int eb = 0; eb < Nb; ++eb) {
        if (buf.passed[static_cast<std::size_t>(eb)] == 0 || clusterOf[eb] != bestCluster) {
            continue;
        }
        if (chosen < 0 ||
            before(columnM[eb], columnA[eb], eb, columnM[chosen], columnA[chosen], chosen)) {
            chosen = eb;
        }
    }
    if (explain != nullptr) {
        explain->centreRows.assign(buf.pointCentres.begin(), buf.pointCentres.end());
        explain->chosenRow = chosen;
    }
    return chosen;
}

// One direction (§3-§4): `table[ea]` = chosen target list entry or -1, for every `ea` with
// `needed[ea]` (all when null). Returns the number of failed mappings among them.
int runDirection(const DirectionContext& ctx, DirectionBuffers& buf, const unsigned char* needed,
                 int* table, DirectionExplanation* explain) {
    const int C = staticAnalysis(ctx, buf, explain);
    const DynamicLayout layout = dynamicLayout(C);
    const int Ea = ctx.a.expressionCount;
    const int Eb = ctx.b.expressionCount;
    sizeTo(buf.dynamicA, static_cast<std::size_t>(Ea) * layout.stride);
    sizeTo(buf.dynamicB, static_cast<std::size_t>(Eb) * layout.stride);
    sizeTo(buf.massDirectionA, static_cast<std::size_t>(Ea));
    sizeTo(buf.massTotalA, static_cast<std::size_t>(Ea));
    sizeTo(buf.massDirectionB, static_cast<std::size_t>(Eb));
    sizeTo(buf.columnMassA, static_cast<std::size_t>(Ea) * kMovementFunctions);
    sizeTo(buf.columnMassB, static_cast<std::size_t>(Eb) * kMovementFunctions);
    sizeTo(buf.maskA, static_cast<std::size_t>(Ea));
    sizeTo(buf.maskB, static_cast<std::size_t>(Eb));
    for (int eb = 0; eb < Eb; ++eb) {
        double* mass =
            buf.columnMassB.data() + static_cast<std::ptrdiff_t>(eb) * kMovementFunctions;
        buf.maskB[static_cast<std::size_t>(eb)] = weightedDynamics(
            ctx.b, buf.weightsB.data(), layout, eb,
            buf.dynamicB.data() + static_cast<std::ptrdiff_t>(eb) * layout.stride, mass);
        buf.massDirectionB[static_cast<std::size_t>(eb)] = massOf(mass, kDirectionMask);
    }
    // The column masses of the targets once more, column-major, for lowerBounds.
    const int EbPadded = padded(Eb);
    sizeTo(buf.massByColumnB, static_cast<std::size_t>(EbPadded) * kMovementFunctions);
    for (int k = 0; k < kMovementFunctions; ++k) {
        double* column = buf.massByColumnB.data() + static_cast<std::ptrdiff_t>(k) * EbPadded;
        for (int eb = 0; eb < EbPadded; ++eb) {
            column[eb] = eb < Eb
                             ? buf.columnMassB[static_cast<std::size_t>(eb) * kMovementFunctions +
                                               static_cast<std::size_t>(k)]
                             : 0.0;
        }
    }
    if (explain != nullptr) {
        explain->selections.assign(static_cast<std::size_t>(Ea), {});
    }
    int failed = 0;
    for (int ea = 0; ea < Ea; ++ea) {
        if (needed != nullptr && needed[ea] == 0) {
            table[ea] = -1;
            continue;
        }
        double* mass =
            buf.columnMassA.data() + static_cast<std::ptrdiff_t>(ea) * kMovementFunctions;
        buf.maskA[static_cast<std::size_t>(ea)] = weightedDynamics(
            ctx.a, buf.weightsA.data(), layout, ea,
            buf.dynamicA.data() + static_cast<std::ptrdiff_t>(ea) * layout.stride, mass);
        buf.massDirectionA[static_cast<std::size_t>(ea)] = massOf(mass, kDirectionMask);
        buf.massTotalA[static_cast<std::size_t>(ea)] = massOf(mass, kDirectionMask | kDistanceMask);
        table[ea] = selectTarget(
            ctx, layout, buf, ea,
            explain != nullptr ? &explain->selections[static_cast<std::size_t>(ea)] : nullptr);
        if (table[ea] < 0) {
            ++failed;
        }
    }
    return failed;
}

struct Reflexive {
    int m1 = 0;
    int m2 = 0;
    int restored = 0;
    double fitMap = 0.0;
    double fitness = 0.0;
    double fitRestored = 0.0;
    double fitLost = 0.0;
};

// §6 from both tables. `backward` needs entries only for the targets `forward` reaches.
Reflexive reflexiveFitness(const ProblemData& data, const int* forward, const int* backward,
                           std::vector<unsigned char>& seen) {
    const int E = data.source.expressionCount;
    const int Eb = data.target.expressionCount;
    const int S = data.source.vertexCount;
    Reflexive r;
    r.m1 = E;
    seen.assign(static_cast<std::size_t>(Eb), 0);
    double error = 0.0;
    int counted = 0;
    const bool skip = data.options.fitMapFailed == FailedMappingCost::Skip;
    for (int j = 0; j < E; ++j) {
        const int f = forward[j];
        int reconstruction = -1;
        if (f >= 0) {
            if (seen[static_cast<std::size_t>(f)] == 0) {
                seen[static_cast<std::size_t>(f)] = 1;
                ++r.m2;
            }
            reconstruction = backward[f];
        }
        if (reconstruction == j) {
            ++r.restored;
        }
        if (reconstruction >= 0) {
            error += data.reconstructionError[static_cast<std::size_t>(j) * E +
                                              static_cast<std::size_t>(reconstruction)];
            ++counted;
        } else if (!skip) {
            error += data.neutralError[static_cast<std::size_t>(j)];
            ++counted;
        }
    }
    r.fitMap = counted > 0 ? error / (static_cast<double>(S) * counted) : 0.0;
    const double m1 = static_cast<double>(r.m1);
    r.fitRestored = (m1 - r.restored) / m1;
    r.fitLost = (m1 - r.m2) / m1;
    r.fitness = r.fitMap + r.fitRestored + 2.0 * r.fitLost;
    return r;
}

void checkPosition(std::span<const double> position) {
    if (position.size() != static_cast<std::size_t>(kPositionDimensions)) {
        throw Error::atField("mapping run", "position",
                             "has " + std::to_string(position.size()) + " values, needs " +
                                 std::to_string(kPositionDimensions));
    }
    for (std::size_t k = 0; k < position.size(); ++k) {
        if (!std::isfinite(position[k])) {
            throw Error::atField("mapping run", "position[" + std::to_string(k) + "]",
                                 "is not a finite number");
        }
    }
}

DirectionParameters halfOf(std::span<const double> position, int half) {
    DirectionParameters p;
    const double* in = position.data() + half * kDirectionDimensions;
    for (int k = 0; k < kWeightCount; ++k) {
        p.weights[static_cast<std::size_t>(k)] = in[k];
    }
    p.staticRadius = in[kStaticRadiusIndex];
    p.dynamicRadius = in[kDynamicRadiusIndex];
    return p;
}

}  // namespace
}  // namespace detail

Workspace::Workspace() : buffers_(std::make_unique<detail::WorkspaceBuffers>()) {}
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

RegionProblem::RegionProblem(const ExpressionSet& source, const Region& sourceRegion,
                             const ExpressionSet& target, const Region& targetRegion,
                             MappingOptions options) {
    options.validate();
    if (!(options.clustering.reject < 1.0)) {
        throw Error::atField("mapping options", "clustering.reject",
                             "must be below 1, or a clustering could find no centre at all");
    }
    auto data = std::make_shared<detail::ProblemData>();
    data->region = sourceRegion.name.empty() ? targetRegion.name : sourceRegion.name;
    data->criterion = options.criterionFor(data->region);
    data->source = detail::buildFace(source, sourceRegion, options.sourceNoise, options, "source");
    data->target = detail::buildFace(target, targetRegion, options.targetNoise, options, "target");
    data->options = std::move(options);
    detail::buildReconstructionErrors(*data, source);
    data_ = std::move(data);
}

RegionProblem::~RegionProblem() = default;
RegionProblem::RegionProblem(const RegionProblem&) = default;
RegionProblem& RegionProblem::operator=(const RegionProblem&) = default;
RegionProblem::RegionProblem(RegionProblem&&) noexcept = default;
RegionProblem& RegionProblem::operator=(RegionProblem&&) noexcept = default;

double RegionProblem::fitness(std::span<const double> position, Workspace& scratch) const {
    detail::checkPosition(position);
    const detail::ProblemData& data = *data_;
    detail::WorkspaceBuffers& ws = *scratch.buffers_;
    const DirectionParameters forwardParameters = detail::halfOf(position, 0);
    const DirectionParameters backwardParameters = detail::halfOf(position, 1);
    const int Ea = data.source.expressionCount;
    const int Eb = data.target.expressionCount;
    detail::sizeTo(ws.forwardTable, static_cast<std::size_t>(Ea));
    detail::sizeTo(ws.backwardTable, static_cast<std::size_t>(Eb));
    detail::sizeTo(ws.needed, static_cast<std::size_t>(Eb));
    const detail::DirectionContext forward{data, data.source, data.target, forwardParameters};
    detail::runDirection(forward, ws.direction, nullptr, ws.forwardTable.data(), nullptr);
    // Only the targets the forward mapping reaches need a backward mapping for the fitness.
    std::fill(ws.needed.begin(), ws.needed.begin() + Eb, 0);
    for (int j = 0; j < Ea; ++j) {
        if (ws.forwardTable[static_cast<std::size_t>(j)] >= 0) {
            ws.needed[static_cast<std::size_t>(ws.forwardTable[static_cast<std::size_t>(j)])] = 1;
        }
    }
    const detail::DirectionContext backward{data, data.target, data.source, backwardParameters};
    detail::runDirection(backward, ws.direction, ws.needed.data(), ws.backwardTable.data(),
                         nullptr);
    return detail::reflexiveFitness(data, ws.forwardTable.data(), ws.backwardTable.data(),
                                    ws.needed)
        .fitness;
}

RegionEvaluation RegionProblem::evaluate(std::span<const double> position, bool explain) const {
    Workspace scratch;
    return evaluate(position, scratch, explain);
}

RegionEvaluation RegionProblem::evaluate(std::span<const double> position, Workspace& scratch,
                                         bool explain) const {
    detail::checkPosition(position);
    const detail::ProblemData& data = *data_;
    detail::WorkspaceBuffers& ws = *scratch.buffers_;
    const DirectionParameters forwardParameters = detail::halfOf(position, 0);
    const DirectionParameters backwardParameters = detail::halfOf(position, 1);
    const int Ea = data.source.expressionCount;
    const int Eb = data.target.expressionCount;
    RegionEvaluation result;
    result.forward.target.assign(static_cast<std::size_t>(Ea), -1);
    result.backward.target.assign(static_cast<std::size_t>(Eb), -1);
    if (explain) {
        result.forwardExplanation.emplace();
        result.backwardExplanation.emplace();
    }
    const detail::DirectionContext forward{data, data.source, data.target, forwardParameters};
    result.forward.failed =
        detail::runDirection(forward, ws.direction, nullptr, result.forward.target.data(),
                             explain ? &*result.forwardExplanation : nullptr);
    const detail::DirectionContext backward{data, data.target, data.source, backwardParameters};
    result.backward.failed =
        detail::runDirection(backward, ws.direction, nullptr, result.backward.target.data(),
                             explain ? &*result.backwardExplanation : nullptr);

    const detail::Reflexive r = detail::reflexiveFitness(data, result.forward.target.data(),
                                                         result.backward.target.data(), ws.needed);
    FitnessParts& parts = result.parts;
    parts.fitness = r.fitness;
    parts.fitMap = r.fitMap;
    parts.fitRestored = r.fitRestored;
    parts.fitLost = r.fitLost;
    parts.m1 = r.m1;
    parts.m2 = r.m2;
    parts.nRestored = r.restored;
    parts.nEb = Eb;
    parts.fitLostLowerBound =
        Ea > Eb ? static_cast<double>(Ea - Eb) / static_cast<double>(Ea) : 0.0;
    parts.failedForward = result.forward.failed;
    parts.failedBackward = result.backward.failed;

    // Per-vertex errors (§6) for the statistics and the colouring.
    const int S = data.source.vertexCount;
    result.reconstructed.assign(static_cast<std::size_t>(Ea), -1);
    result.vertexError.assign(static_cast<std::size_t>(S), 0.0);
    const bool skip = data.options.fitMapFailed == FailedMappingCost::Skip;
    int counted = 0;
    for (int j = 0; j < Ea; ++j) {
        const int f = result.forward.target[static_cast<std::size_t>(j)];
        const int g = f >= 0 ? result.backward.target[static_cast<std::size_t>(f)] : -1;
        result.reconstructed[static_cast<std::size_t>(j)] = g;
        if (g < 0 && skip) {
            continue;
        }
        ++counted;
        for (int i = 0; i < S; ++i) {
            const double* o =
                data.sourceDisplacement.data() + (static_cast<std::ptrdiff_t>(j) * S + i) * 3;
            double dx = -o[0];
            double dy = -o[1];
            double dz = -o[2];
            if (g >= 0) {
                const double* x =
                    data.sourceDisplacement.data() + (static_cast<std::ptrdiff_t>(g) * S + i) * 3;
                dx += x[0];
                dy += x[1];
                dz += x[2];
            }
            result.vertexError[static_cast<std::size_t>(i)] +=
                std::sqrt(dx * dx + dy * dy + dz * dz) /
                data.sourceMaxDisplacement[static_cast<std::size_t>(i)];
        }
    }
    double mean = 0.0;
    for (double& e : result.vertexError) {
        e = counted > 0 ? e / counted : 0.0;
        mean += e;
    }
    mean /= S;
    double squares = 0.0;
    for (double e : result.vertexError) {
        squares += (e - mean) * (e - mean);
    }
    parts.vertexErrorMean = mean;
    parts.vertexErrorStd = S > 1 ? std::sqrt(squares / (S - 1)) : 0.0;
    return result;
}

const std::string& RegionProblem::regionName() const {
    return data_->region;
}
RejectionCriterion RegionProblem::criterion() const {
    return data_->criterion;
}
const MappingOptions& RegionProblem::options() const {
    return data_->options;
}
const FaceRegionSummary& RegionProblem::source() const {
    return data_->source.summary;
}
const FaceRegionSummary& RegionProblem::target() const {
    return data_->target.summary;
}
const std::vector<std::string>& RegionProblem::sourceParameterNames() const {
    return data_->source.parameterNames;
}
const std::vector<std::string>& RegionProblem::targetParameterNames() const {
    return data_->target.parameterNames;
}
const Eigen::VectorXd& RegionProblem::sourceParameters(int listEntry) const {
    return data_->source.parameters.at(static_cast<std::size_t>(listEntry));
}
const Eigen::VectorXd& RegionProblem::targetParameters(int listEntry) const {
    return data_->target.parameters.at(static_cast<std::size_t>(listEntry));
}

std::vector<std::vector<int>> RegionProblem::indistinguishableExpressions(Side side) const {
    const detail::FaceData& face = side == Side::Source ? data_->source : data_->target;
    const int S = face.vertexCount;
    const int E = face.expressionCount;
    // Vertices with identical descriptors s_i get identical rows of W whatever the weights
    // and radii, so only the sum of their movements over each such class can matter.
    std::vector<int> classOf(static_cast<std::size_t>(S), -1);
    int classes = 0;
    for (int i = 0; i < S; ++i) {
        if (classOf[static_cast<std::size_t>(i)] >= 0) {
            continue;
        }
        classOf[static_cast<std::size_t>(i)] = classes;
        const double* si =
            face.descriptors.data() + static_cast<std::ptrdiff_t>(i) * kMembershipFunctions;
        for (int k = i + 1; k < S; ++k) {
            const double* sk =
                face.descriptors.data() + static_cast<std::ptrdiff_t>(k) * kMembershipFunctions;
            if (classOf[static_cast<std::size_t>(k)] < 0 &&
                std::equal(si, si + kMembershipFunctions, sk)) {
                classOf[static_cast<std::size_t>(k)] = classes;
            }
        }
        ++classes;
    }
    const std::size_t length = static_cast<std::size_t>(classes) * kMovementFunctions;
    std::vector<double> profiles(static_cast<std::size_t>(E) * length, 0.0);
    for (int j = 0; j < E; ++j) {
        for (int i = 0; i < S; ++i) {
            const double* dyn = face.movement.data() +
                                (static_cast<std::ptrdiff_t>(j) * S + i) * kMovementFunctions;
            double* profile =
                profiles.data() + static_cast<std::size_t>(j) * length +
                static_cast<std::size_t>(classOf[static_cast<std::size_t>(i)]) * kMovementFunctions;
            for (int k = 0; k < kMovementFunctions; ++k) {
                profile[k] += dyn[k];
            }
        }
    }
    std::vector<int> group(static_cast<std::size_t>(E), -1);
    std::vector<std::vector<int>> groups;
    for (int j = 0; j < E; ++j) {
        if (group[static_cast<std::size_t>(j)] >= 0) {
            continue;
        }
        const double* a = profiles.data() + static_cast<std::size_t>(j) * length;
        std::vector<int> members{j};
        for (int k = j + 1; k < E; ++k) {
            const double* b = profiles.data() + static_cast<std::size_t>(k) * length;
            if (group[static_cast<std::size_t>(k)] < 0 && std::equal(a, a + length, b)) {
                group[static_cast<std::size_t>(k)] = static_cast<int>(groups.size());
                members.push_back(k);
            }
        }
        if (members.size() > 1) {
            groups.push_back(std::move(members));
        }
    }
    return groups;
}

StaticWeights staticWeights(const RowMatrix& weightedSource, const RowMatrix& weightedTarget,
                            const RowMatrix& centres) {
    const Eigen::Index dims = centres.cols();
    if (weightedSource.cols() != dims || weightedTarget.cols() != dims) {
        throw Error::atField("static weights", "columns",
                             "descriptors and centres must have the same number of columns");
    }
    if (centres.rows() == 0 || weightedSource.rows() == 0 || weightedTarget.rows() == 0) {
        throw Error::atField("static weights", "rows",
                             "needs at least one centre and one row per face");
    }
    const int Sa = static_cast<int>(weightedSource.rows());
    const int Sb = static_cast<int>(weightedTarget.rows());
    const int C = static_cast<int>(centres.rows());
    RowMatrix both(Sa + Sb, dims);
    both << weightedSource, weightedTarget;
    std::vector<double> distance(static_cast<std::size_t>(Sa + Sb) * C);
    StaticWeights result;
    result.source.resize(Sa, C);
    result.target.resize(Sb, C);
    detail::computeStaticWeights(both.data(), Sa, Sb, static_cast<int>(dims), centres.data(), C, C,
                                 distance.data(), result.source.data(), result.target.data());
    return result;
}

}  // namespace fm::fec
