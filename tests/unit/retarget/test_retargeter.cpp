// The retargeter's rule (retargeter.hpp) on hand-made mapping tables.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "facemap/core/error.hpp"
#include "facemap/retarget/retargeter.hpp"
#include "facemap/retarget/temporal.hpp"

namespace {

using fm::fec::ExpressionRef;
using fm::fec::MappingPair;
using fm::fec::RegionMapping;
using fm::retarget::Retargeter;

// One index per (parameter, intensity), as in an expression set shared by every region.
int indexOf(const std::string& parameter, double value) {
    static std::map<std::pair<std::string, double>, int> indices;
    return indices.emplace(std::make_pair(parameter, value), static_cast<int>(indices.size()))
        .first->second;
}

ExpressionRef ref(const std::string& parameter, double value) {
    ExpressionRef r;
    r.expression = indexOf(parameter, value);
    r.label = parameter + "@" + std::to_string(value);
    r.parameter = parameter;
    r.intensity = value;
    r.values = {{parameter, value}};
    return r;
}

MappingPair pair(const std::string& source, double t, const std::string& target, double value) {
    return {ref(source, t), ref(target, value)};
}

MappingPair failed(const std::string& source, double t) {
    return {ref(source, t), std::nullopt};
}

RegionMapping region(const std::string& name, std::vector<MappingPair> forward) {
    RegionMapping m;
    m.region = name;
    m.forward = std::move(forward);
    return m;
}

// Source a, b; target x, y, z. Region "mouth" maps a to x then (at 0.75) to y; region "jaw"
// maps a to x throughout, and b to z; the eyebrow maps nothing of a.
fm::fec::MappingTable table() {
    fm::fec::MappingTable t;
    t.sourceFace = "src";
    t.targetFace = "dst";
    t.sourceParameters = {"a", "b"};
    t.targetParameters = {"x", "y", "z"};
    t.regions = {
        region("mouth", {pair("a", 0.25, "x", 0.2), pair("a", 0.5, "x", 0.6),
                         pair("a", 0.75, "y", 0.5), pair("a", 1.0, "y", 1.0)}),
        region("jaw",
               {pair("a", 0.25, "x", 0.4), pair("a", 0.5, "x", 0.4), failed("a", 0.75),
                pair("a", 1.0, "x", 0.8), pair("b", 0.5, "z", 0.5), pair("b", 1.0, "z", 1.0)}),
        region("eyebrow", {failed("b", 0.5)}),
    };
    t.combined = fm::fec::combineRegions(t.regions, t.targetParameters);
    return t;
}

Eigen::VectorXd pose(double a, double b) {
    return Eigen::Vector2d(a, b);
}

TEST(Retargeter, SingleParameterPoseAtATableIntensityIsTheCombinedRowExactly) {
    const fm::fec::MappingTable t = table();
    const Retargeter r(t);
    ASSERT_FALSE(t.combined.empty());
    for (const fm::fec::CombinedMapping& row : t.combined) {
        Eigen::VectorXd source = Eigen::VectorXd::Zero(2);
        source[row.source.parameter == "a" ? 0 : 1] = row.source.intensity;
        const Eigen::VectorXd target = r.apply(source);
        Eigen::VectorXd expected = Eigen::VectorXd::Zero(3);
        for (const auto& [name, value] : row.target) {
            expected[name == "x" ? 0 : (name == "y" ? 1 : 2)] = value;
        }
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(target[k], expected[k]) << row.source.label << " parameter " << k;
        }
    }
    // By hand: a@0.5 -> mouth x 0.6, jaw x 0.4: x = 0.5. a@0.75: mouth y 0.5, jaw failed (the
    // jaw leaves the target at neutral there): y 0.5 and x 0.
    EXPECT_EQ(r.apply(pose(0.75, 0)), Eigen::Vector3d(0.0, 0.5, 0.0));
    EXPECT_DOUBLE_EQ(r.apply(pose(0.5, 0))[0], 0.5);
}

TEST(Retargeter, NeutralGivesNeutralAndHandComputedMidpoints) {
    const Retargeter r(table());
    EXPECT_EQ(r.apply(pose(0, 0)), Eigen::Vector3d::Zero());
    // a = 0.125: mouth x 0.1 (coverage 0.5), jaw x 0.2 (0.5): x = 0.3 / max(1, 1) = 0.3.
    EXPECT_NEAR(r.apply(pose(0.125, 0))[0], 0.3, 1e-15);
    // a = 0.625: mouth halfway from x 0.6 to y 0.5: x 0.3, y 0.25, coverage x 0.5, y 0.5;
    // jaw halfway from x 0.4 (a 0.5) to its failure at 0.75 (x 0, no coverage): x 0.2,
    // coverage 0.5. x = (0.3 + 0.2) / max(1, 1.0), y = 0.25 / 1.
    const Eigen::VectorXd m = r.apply(pose(0.625, 0));
    EXPECT_NEAR(m[0], 0.5, 1e-15);
    EXPECT_NEAR(m[1], 0.25, 1e-15);
    EXPECT_EQ(m[2], 0.0);
    // Beyond the last intensity the curves hold; a side without points stays 0.
    EXPECT_EQ(r.apply(pose(2.0, 0)), r.apply(pose(1.0, 0)));
    EXPECT_EQ(r.apply(pose(-0.5, 0)), Eigen::Vector3d::Zero());
    // Two source parameters add within a region: b moves only z, a only x and y.
    const Eigen::VectorXd both = r.apply(pose(0.5, 0.5));
    EXPECT_DOUBLE_EQ(both[0], 0.5);
    EXPECT_DOUBLE_EQ(both[2], 0.5);
}

TEST(Retargeter, InterpolationIsContinuous) {
    const Retargeter r(table());
    // Lipschitz: the steepest table segment is 0.4 / 0.25 per unit, and the region-count
    // division at most doubles it; a step of h may move a value by at most ~4 h.
    const double h = 1e-7;
    double worst = 0.0;
    for (double a = -0.2; a <= 1.2; a += 0.001) {
        for (double b : {0.0, 0.3, 0.75}) {
            const Eigen::VectorXd d = r.apply(pose(a + h, b)) - r.apply(pose(a, b));
            worst = std::max(worst, d.cwiseAbs().maxCoeff() / h);
        }
    }
    EXPECT_LT(worst, 8.0);
    // Right at every table point and at neutral, from both sides.
    for (double a : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        const Eigen::VectorXd at = r.apply(pose(a, 0));
        EXPECT_LT((r.apply(pose(a - 1e-9, 0)) - at).cwiseAbs().maxCoeff(), 1e-7) << a;
        EXPECT_LT((r.apply(pose(a + 1e-9, 0)) - at).cwiseAbs().maxCoeff(), 1e-7) << a;
    }
}

TEST(Retargeter, ClampsToTargetRangesAndUsesNeutrals) {
    std::vector<fm::retarget::ParameterRange> target{
        {"x", 0.0, 0.45, 0.0}, {"y", -1.0, 1.0, 0.0}, {"z", 0.0, 2.0, 0.0}};
    const Retargeter clamped(table(), std::nullopt, target);
    EXPECT_EQ(clamped.apply(pose(0.5, 0))[0], 0.45);  // 0.5 clamped
    // A source neutral of 0.5 for a: the table's intensities are offsets from it.
    std::vector<fm::retarget::ParameterRange> source{{"a", -1.0, 2.0, 0.5}, {"b", 0, 1, 0}};
    fm::fec::MappingTable t = table();
    for (auto& reg : t.regions) {
        for (auto& p : reg.forward) {
            if (p.source.parameter == "a") {
                p.source.intensity += 0.5;
            }
        }
    }
    const Retargeter shifted(t, source, std::nullopt);
    EXPECT_EQ(shifted.apply(pose(0.5, 0)), Eigen::Vector3d::Zero());
    EXPECT_DOUBLE_EQ(shifted.apply(pose(1.0, 0))[0], 0.5);
}

TEST(Retargeter, RejectsAWrongPoseSize) {
    const Retargeter r(table());
    EXPECT_THROW((void)r.apply(Eigen::VectorXd::Zero(3)), fm::Error);
}

TEST(TemporalQuality, CountsSwitchesBetweenNeighbouringIntensities) {
    const Retargeter r(table());
    int switches = 0;
    int segments = 0;
    fm::retarget::countTableSwitches(r, switches, segments);
    // mouth a: (.25 x, .5 x, .75 y, 1 y) -> 3 segments, 1 switch; jaw a: (.25 x, .5 x,
    // .75 failed, 1 x) -> 1 segment with both ends mapped; jaw b: (.5 z, 1 z) -> 1 segment.
    EXPECT_EQ(segments, 5);
    EXPECT_EQ(switches, 1);
    // A ramp of a from 0 to 1 over 101 frames crosses the mouth's x -> y switch once.
    const int frames = 101;
    std::vector<double> times;
    Eigen::MatrixXd source(frames, 2);
    Eigen::MatrixXd target(frames, 3);
    for (int f = 0; f < frames; ++f) {
        times.push_back(f / 100.0);
        source.row(f) = pose(f / 100.0, 0).transpose();
        target.row(f) = r.apply(source.row(f).transpose()).transpose();
    }
    const auto q = fm::retarget::measureClip(r, times, source, target, {}, {});
    EXPECT_EQ(q.switches, 1);
    EXPECT_DOUBLE_EQ(q.switchesPerSecond, 1.0);
    EXPECT_LT(q.sourceJitter, 1e-12);  // a straight ramp has no second difference...
    EXPECT_GT(q.targetJitter, 0.0);    // ...its retargeting bends at the table points
}

TEST(TemporalQuality, JitterIsTheRmsOfNormalisedSecondDifferences) {
    Eigen::MatrixXd v(4, 2);
    v << 0, 0, 1, 0, 0, 0, 1, 2;
    // Second differences: column 0: -2, 2; column 1: 0, 2 (width 2 -> 0, 1).
    const double expected = std::sqrt((4.0 + 4.0 + 0.0 + 1.0) / 4.0);
    EXPECT_DOUBLE_EQ(fm::retarget::jitter(v, Eigen::Vector2d(1.0, 2.0)), expected);
}

}  // namespace
