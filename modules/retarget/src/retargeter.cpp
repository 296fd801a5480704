#include "facemap/retarget/retargeter.hpp"

#include <algorithm>
#include <cmath>

#include "facemap/core/error.hpp"

namespace fm::retarget {
namespace {

int indexOf(const std::vector<std::string>& names, const std::string& name) {
    const auto found = std::find(names.begin(), names.end(), name);
    return found == names.end() ? -1 : static_cast<int>(found - names.begin());
}

// Neutrals of `names` from `ranges` (0 for a name the ranges do not list).
Eigen::VectorXd neutralsOf(const std::vector<std::string>& names,
                           const std::optional<std::vector<ParameterRange>>& ranges) {
    Eigen::VectorXd neutral = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names.size()));
    if (ranges) {
        for (const ParameterRange& r : *ranges) {
            const int k = indexOf(names, r.name);
            if (k >= 0) {
                neutral[k] = r.neutral;
            }
        }
    }
    return neutral;
}

}  // namespace

std::vector<ParameterRange> rangesOf(const FaceModel& face) {
    std::vector<ParameterRange> ranges;
    for (const Parameter& p : face.parameters) {
        ranges.push_back({p.name, p.minimum, p.maximum, p.neutral});
    }
    return ranges;
}

Retargeter::Retargeter(const fec::MappingTable& table,
                       std::optional<std::vector<ParameterRange>> sourceRanges,
                       std::optional<std::vector<ParameterRange>> targetRanges)
    : sourceNames_(table.sourceParameters), targetNames_(table.targetParameters) {
    if (sourceNames_.empty() || targetNames_.empty()) {
        throw Error("the mapping table lists no source or no target parameters");
    }
    const auto T = static_cast<Eigen::Index>(targetNames_.size());
    sourceNeutral_ = neutralsOf(sourceNames_, sourceRanges);
    targetNeutral_ = neutralsOf(targetNames_, targetRanges);
    targetMinimum_ = Eigen::VectorXd::Constant(T, -std::numeric_limits<double>::infinity());
    targetMaximum_ = Eigen::VectorXd::Constant(T, std::numeric_limits<double>::infinity());
    if (targetRanges) {
        for (const ParameterRange& r : *targetRanges) {
            const int k = indexOf(targetNames_, r.name);
            if (k >= 0) {
                targetMinimum_[k] = r.minimum;
                targetMaximum_[k] = r.maximum;
            }
        }
    }
    for (const fec::RegionMapping& region : table.regions) {
        regionNames_.push_back(region.region);
        std::vector<Curve> curves(sourceNames_.size());
        for (Curve& c : curves) {
            c.points.push_back({0.0, Eigen::VectorXd::Zero(T), Eigen::VectorXd::Zero(T)});
        }
        for (const fec::MappingPair& pair : region.forward) {
            const int k = indexOf(sourceNames_, pair.source.parameter);
            if (k < 0) {
                continue;  // a multi-parameter source expression, or a name not listed
            }
            Point point{pair.source.intensity - sourceNeutral_[k], Eigen::VectorXd::Zero(T),
                        Eigen::VectorXd::Zero(T)};
            if (point.t == 0.0) {
                continue;
            }
            if (!pair.target) {  // failed: the region leaves the target at neutral there
                curves[static_cast<std::size_t>(k)].points.push_back(std::move(point));
                continue;
            }
            for (const auto& [name, value] : pair.target->values) {
                const int x = indexOf(targetNames_, name);
                if (x < 0) {
                    throw Error::atField(
                        table.targetFace, "regions/" + region.region,
                        "maps to '" + name + "', which is not a target parameter of the table");
                }
                point.value[x] = value - targetNeutral_[x];
                point.coverage[x] = point.value[x] != 0.0 ? 1.0 : 0.0;
            }
            curves[static_cast<std::size_t>(k)].points.push_back(std::move(point));
        }
        std::vector<std::vector<double>> points;
        for (Curve& c : curves) {
            std::stable_sort(c.points.begin(), c.points.end(),
                             [](const Point& a, const Point& b) { return a.t < b.t; });
            points.emplace_back();
            for (const Point& p : c.points) {
                if (p.t != 0.0) {
                    points.back().push_back(p.t);
                }
            }
        }
        curves_.push_back(std::move(curves));
        tablePoints_.push_back(std::move(points));
    }
}

bool Retargeter::evaluate(const Curve& curve, double t, Eigen::VectorXd& value,
                          Eigen::VectorXd& coverage) const {
    const std::vector<Point>& p = curve.points;
    if (p.size() == 1 || t == 0.0) {
        return false;  // only the neutral point, or at it
    }
    // First point with p.t >= t.
    const auto upper =
        std::lower_bound(p.begin(), p.end(), t, [](const Point& a, double x) { return a.t < x; });
    if (upper == p.end()) {
        value = p.back().value;  // beyond the outermost positive point: hold it
        coverage = p.back().coverage;
        return true;
    }
    if (upper->t == t || upper == p.begin()) {
        value = upper->value;  // exactly at a point (or below every negative point: hold it)
        coverage = upper->coverage;
        return true;
    }
    const Point& a = *(upper - 1);
    const Point& b = *upper;
    const double s = (t - a.t) / (b.t - a.t);
    value = (1.0 - s) * a.value + s * b.value;
    coverage = (1.0 - s) * a.coverage + s * b.coverage;
    return true;
}

Eigen::VectorXd Retargeter::apply(const Eigen::VectorXd& source) const {
    std::vector<RegionContribution> unused;
    return apply(source, unused);
}

Eigen::VectorXd Retargeter::apply(const Eigen::VectorXd& source,
                                  std::vector<RegionContribution>& contributions) const {
    if (source.size() != static_cast<Eigen::Index>(sourceNames_.size())) {
        throw Error("a source pose needs " + std::to_string(sourceNames_.size()) +
                    " values (one per source parameter of the mapping), got " +
                    std::to_string(source.size()));
    }
    const auto T = static_cast<Eigen::Index>(targetNames_.size());
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(T);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(T);
    Eigen::VectorXd value(T);
    Eigen::VectorXd coverage(T);
    contributions.clear();
    for (std::size_t r = 0; r < curves_.size(); ++r) {
        RegionContribution c{regionNames_[r], Eigen::VectorXd::Zero(T), Eigen::VectorXd::Zero(T)};
        for (std::size_t k = 0; k < sourceNames_.size(); ++k) {
            const double t =
                source[static_cast<Eigen::Index>(k)] - sourceNeutral_[static_cast<Eigen::Index>(k)];
            if (evaluate(curves_[r][k], t, value, coverage)) {
                c.value += value;
                c.coverage = c.coverage.cwiseMax(coverage);
            }
        }
        sum += c.value;
        count += c.coverage;
        contributions.push_back(std::move(c));
    }
    Eigen::VectorXd target(T);
    for (Eigen::Index x = 0; x < T; ++x) {
        const double combined = sum[x] / std::max(1.0, count[x]);
        target[x] = std::clamp(targetNeutral_[x] + combined, targetMinimum_[x], targetMaximum_[x]);
    }
    return target;
}

int Retargeter::dominantTarget(int region, int sourceParameter, double value) const {
    const auto T = static_cast<Eigen::Index>(targetNames_.size());
    Eigen::VectorXd y(T);
    Eigen::VectorXd c(T);
    const Curve& curve =
        curves_.at(static_cast<std::size_t>(region)).at(static_cast<std::size_t>(sourceParameter));
    if (!evaluate(curve, value - sourceNeutral_[sourceParameter], y, c)) {
        return -1;
    }
    Eigen::Index best = -1;
    const double largest = y.cwiseAbs().maxCoeff(&best);
    return largest > 0.0 ? static_cast<int>(best) : -1;
}

Eigen::VectorXd Retargeter::sourceNeutral() const {
    return sourceNeutral_;
}

}  // namespace fm::retarget
