// Lawson-Hanson NNLS on hand-computed cases; the switch-penalised and blended selections on
// CANDIDE-3 -> Waters against fec's own evaluation.

#include <gtest/gtest.h>

#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/retarget/nnls.hpp"
#include "facemap/retarget/selection.hpp"

namespace {

using fm::retarget::nonNegativeLeastSquares;

TEST(Nnls, FeasibleLeastSquaresSolutionIsKept) {
    // Normal equations [[2,1],[1,2]] x = [4,5]: x = (1, 2), an exact fit.
    Eigen::MatrixXd a(3, 2);
    a << 1, 0, 0, 1, 1, 1;
    const auto r = nonNegativeLeastSquares(a, Eigen::Vector3d(1, 2, 3));
    EXPECT_NEAR(r.x[0], 1.0, 1e-14);
    EXPECT_NEAR(r.x[1], 2.0, 1e-14);
    EXPECT_NEAR(r.residual, 0.0, 1e-14);
    EXPECT_TRUE(r.converged);
}

TEST(Nnls, InfeasibleLeastSquaresSolutionMovesToTheBound) {
    // Unconstrained: x = (3, -1). With x2 = 0: x1 = 1, residual 1; with x1 = 0: x2 = 0.2,
    // residual sqrt(1.8). So x = (1, 0), and the gradient of x2 there, (2,1).(0,-1) = -1 < 0.
    Eigen::MatrixXd a(2, 2);
    a << 1, 2, 0, 1;
    const auto r = nonNegativeLeastSquares(a, Eigen::Vector2d(1, -1));
    EXPECT_NEAR(r.x[0], 1.0, 1e-14);
    EXPECT_EQ(r.x[1], 0.0);
    EXPECT_NEAR(r.residual, 1.0, 1e-14);
    // Identity with a negative entry: the negative component is clipped to 0.
    const auto s =
        nonNegativeLeastSquares(Eigen::MatrixXd::Identity(3, 3), Eigen::Vector3d(2, -1, 0.5));
    EXPECT_EQ(s.x, Eigen::Vector3d(2, 0, 0.5));
    EXPECT_DOUBLE_EQ(s.residual, 1.0);
}

TEST(Nnls, RecoversANonNegativeCombination) {
    Eigen::MatrixXd a(6, 4);
    a << 1, 0.2, 0.0, 0.5, 0.1, 1, 0.3, 0.2, 0.0, 0.4, 1, 0.1, 0.3, 0.0, 0.2, 1, 0.5, 0.5, 0.0, 0.3,
        0.2, 0.1, 0.6, 0.0;
    const Eigen::Vector4d truth(0.5, 0.0, 2.0, 0.25);
    const auto r = nonNegativeLeastSquares(a, a * truth);
    EXPECT_LT((r.x - truth).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_TRUE((r.x.array() >= 0.0).all());
    // Zero columns and an empty problem.
    EXPECT_EQ(nonNegativeLeastSquares(Eigen::MatrixXd::Zero(2, 2), Eigen::Vector2d(1, 1)).x,
              Eigen::Vector2d::Zero());
    EXPECT_EQ(nonNegativeLeastSquares(Eigen::MatrixXd(2, 0), Eigen::Vector2d(3, 4)).residual, 5.0);
}

struct Pair {
    fm::PluginManager manager;
    fm::LoadedFace candide;
    fm::LoadedFace waters;
    fm::ExpressionSet source;
    fm::ExpressionSet target;
    std::vector<fm::fec::RegionProblem> problems;
};

const Pair& pair() {
    static const Pair* p = [] {
        auto* pair = new Pair;
        pair->manager.loadDefaults();
        pair->candide = pair->manager.loadFace("candide3");
        pair->waters = pair->manager.loadFace("waters");
        pair->source = fm::extractExpressions(*pair->candide.model, {});
        pair->target = fm::extractExpressions(*pair->waters.model, {});
        for (const char* region : {"mouth", "jaw", "left_eyebrow", "right_eyebrow"}) {
            pair->problems.emplace_back(pair->source, *pair->candide.regions->find(region),
                                        pair->target, *pair->waters.regions->find(region));
        }
        return pair;
    }();
    return *p;
}

TEST(SwitchPenalisedSelection, PenaltyZeroIsFecsSelectionAndFitness) {
    const auto position = fm::fec::MappingParameters::manualDefaults().position();
    for (const auto& problem : pair().problems) {
        const auto ev = problem.evaluate(position);
        const auto sel =
            fm::retarget::selectRegion(problem, pair().source, pair().target, position, {});
        ASSERT_EQ(sel.forward.size(), ev.forward.target.size());
        for (std::size_t j = 0; j < sel.forward.size(); ++j) {
            const int mine = sel.forward[j].empty() ? -1 : sel.forward[j].front().targetEntry;
            EXPECT_EQ(mine, ev.forward.target[j]) << problem.regionName() << " entry " << j;
        }
        const auto& p = sel.mapping.parts;
        EXPECT_NEAR(p.fitness, ev.parts.fitness, 1e-12) << problem.regionName();
        EXPECT_NEAR(p.fitMap, ev.parts.fitMap, 1e-12);
        EXPECT_NEAR(p.vertexErrorStd, ev.parts.vertexErrorStd, 1e-12);
        EXPECT_EQ(p.nRestored, ev.parts.nRestored);
        EXPECT_EQ(p.m2, ev.parts.m2);
        EXPECT_EQ(p.failedForward, ev.parts.failedForward);
    }
}

TEST(SwitchPenalisedSelection, ALargePenaltyRemovesSwitches) {
    const auto position = fm::fec::MappingParameters::manualDefaults().position();
    int before = 0;
    int after = 0;
    for (const auto& problem : pair().problems) {
        before += fm::retarget::selectRegion(problem, pair().source, pair().target, position, {})
                      .switches;
        fm::retarget::SelectionOptions o;
        o.switchPenalty = 100.0;
        after +=
            fm::retarget::selectRegion(problem, pair().source, pair().target, position, o).switches;
    }
    EXPECT_GT(before, 0);
    EXPECT_LT(after, before);
    std::cout << "table switches, manual parameters: penalty 0: " << before
              << ", penalty 100: " << after << "\n";
}

TEST(BlendedSelection, ComponentsAreNonNegativeAndFitnessIsConsistent) {
    const auto position = fm::fec::MappingParameters::manualDefaults().position();
    fm::retarget::SelectionOptions o;
    o.blended = true;
    int blends = 0;
    for (const auto& problem : pair().problems) {
        const auto sel =
            fm::retarget::selectRegion(problem, pair().source, pair().target, position, o);
        const auto& p = sel.mapping.parts;
        EXPECT_NEAR(p.fitness, p.fitMap + p.fitRestored + 2 * p.fitLost, 1e-12);
        EXPECT_LE(p.m2, p.nEb);
        for (std::size_t j = 0; j < sel.forward.size(); ++j) {
            EXPECT_LE(sel.forward[j].size(), 3u);
            for (std::size_t k = 0; k < sel.forward[j].size(); ++k) {
                EXPECT_GT(sel.forward[j][k].weight, 0.0);
                if (k > 0) {
                    EXPECT_LE(sel.forward[j][k].weight, sel.forward[j][k - 1].weight);
                }
            }
            blends += sel.forward[j].size() > 1 ? 1 : 0;
            EXPECT_EQ(sel.forward[j].empty(), !sel.mapping.forward[j].target.has_value());
        }
    }
    EXPECT_GT(blends, 0);  // some source expressions really are blends
}

}  // namespace
