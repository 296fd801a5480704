#include "facemap/retarget/temporal.hpp"

#include <cmath>

namespace fm::retarget {
namespace {

Eigen::VectorXd widthsOf(const std::vector<std::string>& names,
                         const std::vector<ParameterRange>& ranges) {
    Eigen::VectorXd widths = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(names.size()));
    for (std::size_t k = 0; k < names.size(); ++k) {
        for (const ParameterRange& r : ranges) {
            const double width = r.maximum - r.minimum;
            if (r.name == names[k] && std::isfinite(width) && width > 0.0) {
                widths[static_cast<Eigen::Index>(k)] = width;
            }
        }
    }
    return widths;
}

}  // namespace

double jitter(const Eigen::MatrixXd& values, const Eigen::VectorXd& widths) {
    if (values.rows() < 3 || values.cols() == 0) {
        return 0.0;
    }
    double sum = 0.0;
    for (Eigen::Index f = 1; f + 1 < values.rows(); ++f) {
        for (Eigen::Index k = 0; k < values.cols(); ++k) {
            const double d = (values(f + 1, k) - 2.0 * values(f, k) + values(f - 1, k)) / widths[k];
            sum += d * d;
        }
    }
    return std::sqrt(sum / static_cast<double>((values.rows() - 2) * values.cols()));
}

void countTableSwitches(const Retargeter& retargeter, int& switches, int& segments) {
    switches = 0;
    segments = 0;
    const auto& table = retargeter.tablePoints();
    for (std::size_t r = 0; r < table.size(); ++r) {
        for (std::size_t k = 0; k < table[r].size(); ++k) {
            const std::vector<double>& t = table[r][k];
            for (std::size_t i = 1; i < t.size(); ++i) {
                if ((t[i - 1] > 0.0) != (t[i] > 0.0)) {
                    continue;  // across neutral
                }
                const int a = retargeter.dominantTarget(
                    static_cast<int>(r), static_cast<int>(k),
                    t[i - 1] + retargeter.sourceNeutral()[static_cast<Eigen::Index>(k)]);
                const int b = retargeter.dominantTarget(
                    static_cast<int>(r), static_cast<int>(k),
                    t[i] + retargeter.sourceNeutral()[static_cast<Eigen::Index>(k)]);
                if (a >= 0 && b >= 0) {
                    ++segments;
                    switches += a != b ? 1 : 0;
                }
            }
        }
    }
}

TemporalQuality measureClip(const Retargeter& retargeter, const std::vector<double>& times,
                            const Eigen::MatrixXd& source, const Eigen::MatrixXd& target,
                            const std::vector<ParameterRange>& sourceRanges,
                            const std::vector<ParameterRange>& targetRanges) {
    TemporalQuality q;
    q.frames = static_cast<int>(source.rows());
    q.duration = times.empty() ? 0.0 : times.back() - times.front();
    q.sourceJitter = jitter(source, widthsOf(retargeter.sourceParameters(), sourceRanges));
    q.targetJitter = jitter(target, widthsOf(retargeter.targetParameters(), targetRanges));
    const Eigen::VectorXd neutral = retargeter.sourceNeutral();
    const int regions = static_cast<int>(retargeter.regions().size());
    for (Eigen::Index f = 1; f < source.rows(); ++f) {
        for (int r = 0; r < regions; ++r) {
            for (Eigen::Index k = 0; k < source.cols(); ++k) {
                const double a = source(f - 1, k) - neutral[k];
                const double b = source(f, k) - neutral[k];
                if (a == 0.0 || b == 0.0 || (a > 0.0) != (b > 0.0)) {
                    continue;
                }
                const int from =
                    retargeter.dominantTarget(r, static_cast<int>(k), source(f - 1, k));
                const int to = retargeter.dominantTarget(r, static_cast<int>(k), source(f, k));
                if (from >= 0 && to >= 0 && from != to) {
                    ++q.switches;
                }
            }
        }
    }
    q.switchesPerSecond = q.duration > 0.0 ? q.switches / q.duration : 0.0;
    countTableSwitches(retargeter, q.tableSwitches, q.tableSegments);
    return q;
}

}  // namespace fm::retarget
