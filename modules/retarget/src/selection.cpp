#include "facemap/retarget/selection.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "facemap/fec/membership.hpp"
#include "facemap/retarget/nnls.hpp"

namespace fm::retarget {
namespace {

using fec::kMovementFunctions;

// The 11 movement memberships of every active vertex in every listed expression (§2), as
// RegionProblem computes them: S x 11 per list entry.
std::vector<Eigen::MatrixXd> dynamics(const ExpressionSet& set, const fec::FaceRegionSummary& face,
                                      const fec::MappingOptions& options) {
    const auto S = static_cast<Eigen::Index>(face.activeVertices.size());
    const std::size_t E = face.expressions.size();
    std::vector<Eigen::MatrixXd> displacement2d(E, Eigen::MatrixXd(S, 2));
    Eigen::VectorXd vertexMax = Eigen::VectorXd::Zero(S);
    for (std::size_t e = 0; e < E; ++e) {
        const Positions& p =
            set.expressions[static_cast<std::size_t>(face.expressions[e])].positions;
        for (Eigen::Index i = 0; i < S; ++i) {
            const int v = face.activeVertices[static_cast<std::size_t>(i)];
            displacement2d[e](i, 0) = p(v, 0) - set.neutral(v, 0);
            displacement2d[e](i, 1) = p(v, 1) - set.neutral(v, 1);
            vertexMax[i] = std::max(vertexMax[i], displacement2d[e].row(i).norm());
        }
    }
    const double regionMax = S > 0 ? vertexMax.maxCoeff() : 0.0;
    std::vector<Eigen::MatrixXd> out(E, Eigen::MatrixXd::Zero(S, kMovementFunctions));
    for (std::size_t e = 0; e < E; ++e) {
        for (Eigen::Index i = 0; i < S; ++i) {
            const double dx = displacement2d[e](i, 0);
            const double dy = displacement2d[e](i, 1);
            const double length = std::hypot(dx, dy);
            const double scale = options.distanceNormalisation == fec::DistanceNormalisation::Vertex
                                     ? vertexMax[i]
                                     : regionMax;
            const double n = scale > 0.0 ? fec::quantiseUnit(length / scale) : 0.0;
            double memberships[kMovementFunctions];
            fec::movementMemberships(dx, dy, n, length > face.noiseThreshold, options.memberships,
                                     memberships);
            for (int c = 0; c < kMovementFunctions; ++c) {
                out[e](i, c) = memberships[c];
            }
        }
    }
    return out;
}

// The parameter a listed expression was made from, else its largest value's.
int parameterOf(const ExpressionSet& set, int setIndex) {
    const Expression& e = set.expressions[static_cast<std::size_t>(setIndex)];
    if (e.parameter >= 0) {
        return e.parameter;
    }
    Eigen::Index k = 0;
    e.parameters.cwiseAbs().maxCoeff(&k);
    return static_cast<int>(k);
}

struct Candidate {
    double a = 0.0;
    double m = 0.0;
    int row = -1;
};

// §4 step 7 with the switch penalty (see selection.hpp). -1 when no row passed.
int penalisedChoice(const fec::DirectionExplanation::Selection& sel,
                    const std::vector<int>& targetParameter, int previous, double penalty) {
    auto cost = [&](int row) {
        return previous >= 0 && targetParameter[static_cast<std::size_t>(row)] != previous ? penalty
                                                                                           : 0.0;
    };
    std::map<int, std::pair<double, double>> clusterScore;  // centre index -> (A, M)
    const auto rows = static_cast<int>(sel.errorPoints.rows());
    for (int b = 0; b < rows; ++b) {
        if (!sel.passed[static_cast<std::size_t>(b)]) {
            continue;
        }
        const std::pair<double, double> key{sel.errorPoints(b, 0) + cost(b), sel.errorPoints(b, 1)};
        const int c = sel.cluster[static_cast<std::size_t>(b)];
        const auto found = clusterScore.find(c);
        if (found == clusterScore.end() || key < found->second) {
            clusterScore[c] = key;
        }
    }
    if (clusterScore.empty()) {
        return -1;
    }
    int bestCluster = clusterScore.begin()->first;
    for (const auto& [c, key] : clusterScore) {
        if (key < clusterScore[bestCluster]) {
            bestCluster = c;  // strict: ties keep the lower centre index
        }
    }
    int chosen = -1;
    std::tuple<double, double, int> bestKey{0.0, 0.0, 0};
    for (int b = 0; b < rows; ++b) {
        if (!sel.passed[static_cast<std::size_t>(b)] ||
            sel.cluster[static_cast<std::size_t>(b)] != bestCluster) {
            continue;
        }
        const std::tuple<double, double, int> key{sel.errorPoints(b, 1) + cost(b),
                                                  sel.errorPoints(b, 0), b};
        if (chosen < 0 || key < bestKey) {
            chosen = b;
            bestKey = key;
        }
    }
    return chosen;
}

Eigen::VectorXd flatten(const Eigen::MatrixXd& m) {
    Eigen::VectorXd v(m.size());
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
        for (Eigen::Index j = 0; j < m.cols(); ++j) {
            v[k++] = m(i, j);
        }
    }
    return v;
}

std::vector<BlendComponent> blend(const Eigen::VectorXd& sourceDynamics,
                                  const std::vector<Eigen::VectorXd>& targetDynamics,
                                  const std::vector<int>& candidates,
                                  const SelectionOptions& options) {
    std::vector<int> kept = candidates;
    for (int round = 0; round < 2 && !kept.empty(); ++round) {
        Eigen::MatrixXd a(sourceDynamics.size(), static_cast<Eigen::Index>(kept.size()));
        for (std::size_t k = 0; k < kept.size(); ++k) {
            a.col(static_cast<Eigen::Index>(k)) = targetDynamics[static_cast<std::size_t>(kept[k])];
        }
        const NnlsResult r = nonNegativeLeastSquares(a, sourceDynamics);
        const double largest = r.x.size() > 0 ? r.x.maxCoeff() : 0.0;
        if (!(largest > 0.0)) {
            return {};
        }
        std::vector<BlendComponent> components;
        for (std::size_t k = 0; k < kept.size(); ++k) {
            const double w = r.x[static_cast<Eigen::Index>(k)];
            if (w >= options.blendFloor * largest) {
                components.push_back({kept[k], w});
            }
        }
        std::stable_sort(
            components.begin(), components.end(),
            [](const BlendComponent& x, const BlendComponent& y) { return x.weight > y.weight; });
        if (static_cast<int>(components.size()) > options.maxComponents) {
            components.resize(static_cast<std::size_t>(options.maxComponents));
        }
        if (round == 1 || components.size() == kept.size()) {
            return components;
        }
        kept.clear();
        for (const BlendComponent& c : components) {
            kept.push_back(c.targetEntry);
        }
        std::sort(kept.begin(), kept.end());
    }
    return {};
}

std::string number(double x) {
    std::ostringstream out;
    out << x;
    return out.str();
}

}  // namespace

RegionSelection selectRegion(const fec::RegionProblem& problem, const ExpressionSet& source,
                             const ExpressionSet& target, std::span<const double> position,
                             const SelectionOptions& options) {
    const fec::RegionEvaluation ev = problem.evaluate(position, true);
    const fec::DirectionExplanation& fx = *ev.forwardExplanation;
    const fec::FaceRegionSummary& a = problem.source();
    const fec::FaceRegionSummary& b = problem.target();
    const std::size_t Ea = a.expressions.size();
    const std::size_t Eb = b.expressions.size();
    std::vector<int> targetParameter(Eb);
    for (std::size_t k = 0; k < Eb; ++k) {
        targetParameter[k] = parameterOf(target, b.expressions[k]);
    }

    RegionSelection result;
    result.forward.assign(Ea, {});
    // Source entries by parameter and side, from neutral outwards.
    std::map<std::pair<int, bool>, std::vector<std::pair<double, int>>> chains;
    for (std::size_t j = 0; j < Ea; ++j) {
        const Expression& e = source.expressions[static_cast<std::size_t>(a.expressions[j])];
        chains[{parameterOf(source, a.expressions[j]), e.intensity > 0.0}].push_back(
            {std::abs(e.intensity), static_cast<int>(j)});
    }
    for (auto& [key, chain] : chains) {
        std::sort(chain.begin(), chain.end());
    }

    if (!options.blended) {
        for (const auto& [key, chain] : chains) {
            int previous = -1;
            for (const auto& [magnitude, j] : chain) {
                const int row = penalisedChoice(fx.selections[static_cast<std::size_t>(j)],
                                                targetParameter, previous, options.switchPenalty);
                if (row >= 0) {
                    result.forward[static_cast<std::size_t>(j)] = {{row, 1.0}};
                    previous = targetParameter[static_cast<std::size_t>(row)];
                }
            }
        }
    } else {
        const auto C = fx.sourceWeights.cols();
        const auto dynA = dynamics(source, a, problem.options());
        const auto dynB = dynamics(target, b, problem.options());
        std::vector<Eigen::VectorXd> wdynB;
        for (std::size_t k = 0; k < Eb; ++k) {
            wdynB.push_back(flatten(fx.targetWeights.transpose() * dynB[k]) /
                            static_cast<double>(C));
        }
        for (std::size_t j = 0; j < Ea; ++j) {
            const auto& sel = fx.selections[j];
            std::vector<int> candidates;
            for (std::size_t k = 0; k < Eb; ++k) {
                if (sel.passed[k]) {
                    candidates.push_back(static_cast<int>(k));
                }
            }
            const Eigen::VectorXd wdynA =
                flatten(fx.sourceWeights.transpose() * dynA[j]) / static_cast<double>(C);
            result.forward[j] = blend(wdynA, wdynB, candidates, options);
        }
    }

    // Reflexive fitness (§6) of the new forward mapping with fec's backward mapping.
    const auto S = a.activeVertices.size();
    std::vector<double> maxDisplacement(S, 0.0);
    auto displacement = [&](std::size_t j, std::size_t i) -> Eigen::RowVector3d {
        const int v = a.activeVertices[i];
        return source.expressions[static_cast<std::size_t>(a.expressions[j])].positions.row(v) -
               source.neutral.row(v);
    };
    for (std::size_t i = 0; i < S; ++i) {
        for (std::size_t j = 0; j < Ea; ++j) {
            maxDisplacement[i] = std::max(maxDisplacement[i], displacement(j, i).norm());
        }
    }
    fec::FitnessParts parts = ev.parts;
    parts.m1 = static_cast<int>(Ea);
    parts.failedForward = 0;
    parts.nRestored = 0;
    std::set<int> distinct;
    std::vector<double> vertexError(S, 0.0);
    for (std::size_t j = 0; j < Ea; ++j) {
        const auto& components = result.forward[j];
        if (components.empty()) {
            ++parts.failedForward;
        } else {
            distinct.insert(components.front().targetEntry);
            if (ev.backward.target[static_cast<std::size_t>(components.front().targetEntry)] ==
                static_cast<int>(j)) {
                ++parts.nRestored;
            }
        }
        for (std::size_t i = 0; i < S; ++i) {
            Eigen::RowVector3d reconstructed = Eigen::RowVector3d::Zero();
            for (const BlendComponent& c : components) {
                const int back = ev.backward.target[static_cast<std::size_t>(c.targetEntry)];
                if (back >= 0) {
                    reconstructed += c.weight * displacement(static_cast<std::size_t>(back), i);
                }
            }
            vertexError[i] += (reconstructed - displacement(j, i)).norm() / maxDisplacement[i];
        }
    }
    double sum = 0.0;
    for (double& e : vertexError) {
        e /= static_cast<double>(Ea);
        sum += e;
    }
    parts.fitMap = sum / static_cast<double>(S);
    double squares = 0.0;
    for (double e : vertexError) {
        squares += (e - parts.fitMap) * (e - parts.fitMap);
    }
    parts.vertexErrorMean = parts.fitMap;
    parts.vertexErrorStd = S > 1 ? std::sqrt(squares / static_cast<double>(S - 1)) : 0.0;
    parts.m2 = static_cast<int>(distinct.size());
    parts.fitRestored = static_cast<double>(parts.m1 - parts.nRestored) / parts.m1;
    parts.fitLost = static_cast<double>(parts.m1 - parts.m2) / parts.m1;
    parts.fitness = parts.fitMap + parts.fitRestored + 2.0 * parts.fitLost;

    // The pairs, with blended targets written as their parameter values.
    result.mapping =
        fec::describeRegion(problem, fec::MappingParameters::fromPosition(position), ev);
    result.mapping.parts = parts;
    const auto& names = problem.targetParameterNames();
    for (std::size_t j = 0; j < Ea; ++j) {
        const auto& components = result.forward[j];
        auto& pair = result.mapping.forward[j];
        pair.target.reset();
        if (components.empty()) {
            continue;
        }
        fec::ExpressionRef ref;
        ref.expression = b.expressions[static_cast<std::size_t>(components.front().targetEntry)];
        Eigen::VectorXd values = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names.size()));
        for (const BlendComponent& c : components) {
            values += c.weight * problem.targetParameters(c.targetEntry);
            ref.label += (ref.label.empty() ? "" : " + ") +
                         (c.weight == 1.0 ? std::string() : number(c.weight) + " ") +
                         b.expressionLabels[static_cast<std::size_t>(c.targetEntry)];
        }
        for (Eigen::Index k = 0; k < values.size(); ++k) {
            if (values[k] != 0.0) {
                ref.values.emplace_back(names[static_cast<std::size_t>(k)], values[k]);
            }
        }
        if (ref.values.size() == 1) {
            ref.parameter = ref.values.front().first;
            ref.intensity = ref.values.front().second;
        }
        pair.target = ref;
    }
    // Table switches.
    for (const auto& [key, chain] : chains) {
        int previous = -1;
        for (const auto& [magnitude, j] : chain) {
            const auto& components = result.forward[static_cast<std::size_t>(j)];
            if (components.empty()) {
                previous = -1;
                continue;
            }
            const int now =
                targetParameter[static_cast<std::size_t>(components.front().targetEntry)];
            if (previous >= 0 && now != previous) {
                ++result.switches;
            }
            previous = now;
        }
    }
    return result;
}

double selectionFitness(const fec::RegionProblem& problem, const ExpressionSet& source,
                        const ExpressionSet& target, std::span<const double> position,
                        const SelectionOptions& options) {
    return selectRegion(problem, source, target, position, options).mapping.parts.fitness;
}

}  // namespace fm::retarget
