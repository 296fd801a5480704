#pragma once
// Retargeting: a trained mapping table (fec's facemap.mapping-table) applied to any source
// pose, not only to the single-parameter expressions it was trained on.
//
// The rule, for a source parameter vector p (values of the table's source parameters):
//  1. Offsets. Each source value becomes its offset from the source neutral (0 when the source
//     face is not given); mapped target values become offsets from the target neutral.
//  2. Curves. For each region r and source parameter k the table gives points (t, y): the
//     intensity t of the source expression k@t (as an offset) and the target offset vector y
//     of its mapping. The point (0, 0) is added: neutral maps to neutral. A failed mapping
//     is a point with y = 0 and no coverage (the region does not move the target there, as
//     in the table), so the table is reproduced exactly; multi-parameter source expressions
//     are not used. Between points the curve is linear; beyond the
//     outermost point of a side it holds that point's value (no extrapolation); a side with
//     no point stays 0 (a table with only positive intensities ignores negative values).
//     Beside y each point carries a coverage c: 1 for each target parameter the mapping moves,
//     0 otherwise (0 at neutral), interpolated the same way.
//  3. Within a region, contributions add up: v_r = sum_k y_rk(p_k), and the region covers a
//     target parameter as much as its most covering source parameter: w_r = max_k c_rk(p_k).
//  4. Regions combine as ALGORITHM.md §4 does (the mean of the non-zero values over the
//     regions), made continuous: x = sum_r v_r / max(1, sum_r w_r). At a table point only
//     the regions that map it to a target parameter have w_r = 1, so the result is exactly
//     the table's combined row; between points the region count fades in and out instead of
//     jumping.
//  5. The target value is its neutral plus x, clamped to the target parameter's range (when
//     the target face is given).
// The result is continuous in p and exactly the neutral target at the neutral source.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "facemap/core/face_model.hpp"
#include "facemap/fec/mapping_table.hpp"

namespace fm::retarget {

// What the retargeter knows of one side's parameters: neutral and range.
struct ParameterRange {
    std::string name;
    double minimum = -std::numeric_limits<double>::infinity();
    double maximum = std::numeric_limits<double>::infinity();
    double neutral = 0.0;
};

[[nodiscard]] std::vector<ParameterRange> rangesOf(const FaceModel& face);

// One region's contribution to one pose (for inspection and the temporal measures).
struct RegionContribution {
    std::string region;
    Eigen::VectorXd value;     // v_r, target offsets
    Eigen::VectorXd coverage;  // w_r
};

class Retargeter {
  public:
    // Throws fm::Error when the table has no source or target parameters. Without ranges both
    // neutrals are 0 and nothing is clamped.
    explicit Retargeter(const fec::MappingTable& table,
                        std::optional<std::vector<ParameterRange>> sourceRanges = std::nullopt,
                        std::optional<std::vector<ParameterRange>> targetRanges = std::nullopt);

    [[nodiscard]] const std::vector<std::string>& sourceParameters() const { return sourceNames_; }
    [[nodiscard]] const std::vector<std::string>& targetParameters() const { return targetNames_; }
    [[nodiscard]] const std::vector<std::string>& regions() const { return regionNames_; }

    // `source`: one value per source parameter (absolute, as in the source face). Returns one
    // absolute value per target parameter. Throws fm::Error for a wrong size.
    [[nodiscard]] Eigen::VectorXd apply(const Eigen::VectorXd& source) const;
    // The same with each region's v_r and w_r.
    [[nodiscard]] Eigen::VectorXd apply(const Eigen::VectorXd& source,
                                        std::vector<RegionContribution>& contributions) const;

    // The target parameter a region's curve of source parameter k is dominated by at source
    // value `value` (the largest |y| component), or -1 when it does not move the target.
    [[nodiscard]] int dominantTarget(int region, int sourceParameter, double value) const;

    // Source value of the neutral pose.
    [[nodiscard]] Eigen::VectorXd sourceNeutral() const;

    // The mapped (non-neutral) intensities of each curve, as offsets, ascending:
    // [region][source parameter].
    [[nodiscard]] const std::vector<std::vector<std::vector<double>>>& tablePoints() const {
        return tablePoints_;
    }

  private:
    struct Point {
        double t = 0.0;
        Eigen::VectorXd value;
        Eigen::VectorXd coverage;
    };
    struct Curve {
        std::vector<Point> points;  // ascending t, holds (0, 0)
    };
    // Interpolates a curve at offset t into (value, coverage); false when it is identically 0.
    bool evaluate(const Curve& curve, double t, Eigen::VectorXd& value,
                  Eigen::VectorXd& coverage) const;

    std::vector<std::string> sourceNames_;
    std::vector<std::string> targetNames_;
    std::vector<std::string> regionNames_;
    Eigen::VectorXd sourceNeutral_;
    Eigen::VectorXd targetNeutral_;
    Eigen::VectorXd targetMinimum_;
    Eigen::VectorXd targetMaximum_;
    std::vector<std::vector<Curve>> curves_;  // [region][source parameter]
    std::vector<std::vector<std::vector<double>>> tablePoints_;
};

}  // namespace fm::retarget
