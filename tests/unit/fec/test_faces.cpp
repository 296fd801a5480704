// The mapping engine on the shipped faces (loaded through their plugins).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "facemap/fec/region_problem.hpp"
#include "facemap/plugin/plugin_manager.hpp"

namespace {

using fm::fec::MappingParameters;
using fm::fec::RegionProblem;

struct Face {
    fm::LoadedFace loaded;
    fm::ExpressionSet set;
    const fm::Region& region(const std::string& name) const {
        const fm::Region* r = loaded.regions->find(name);
        if (r == nullptr) {
            throw std::runtime_error("no region " + name);
        }
        return *r;
    }
};

const Face& candide() {
    static const Face face = [] {
        static fm::PluginManager manager;
        manager.loadDefaults();
        Face f{manager.loadFace("candide3"), {}};
        f.set = fm::extractExpressions(*f.loaded.model, {});
        return f;
    }();
    return face;
}

const Face& waters() {
    static const Face face = [] {
        static fm::PluginManager manager;
        manager.loadDefaults();
        Face f{manager.loadFace("waters"), {}};
        f.set = fm::extractExpressions(*f.loaded.model, {});
        return f;
    }();
    return face;
}

std::array<double, 32> zeroRadii() {
    MappingParameters p;
    p.forward.weights.fill(1.0);
    p.backward = p.forward;
    return p.position();
}

std::vector<std::string> labelsOf(const RegionProblem& problem, const std::vector<int>& group) {
    std::vector<std::string> labels;
    for (int j : group) {
        labels.push_back(problem.source().expressionLabels[static_cast<std::size_t>(j)]);
    }
    return labels;
}

// The group holding `label`, as labels (empty if it is in none).
std::set<std::string> groupOf(const RegionProblem& problem, const std::string& label) {
    for (const auto& g : problem.indistinguishableExpressions(fm::fec::Side::Source)) {
        const auto labels = labelsOf(problem, g);
        if (std::find(labels.begin(), labels.end(), label) != labels.end()) {
            return {labels.begin(), labels.end()};
        }
    }
    return {};
}

// CANDIDE-3 mapped onto itself with zero radii restores exactly the expressions that are the
// first of their group of indistinguishable expressions (or in none): every other member maps
// to the first, whose backward mapping is itself.
TEST(Candide3SelfMapping, ZeroRadiiRestoreAllButTheIndistinguishable) {
    const Face& c = candide();
    const std::map<std::string, int> expectedLost{{"mouth", 31},       {"jaw", 2},
                                                  {"left_eyebrow", 1}, {"right_eyebrow", 1},
                                                  {"left_eye", 3},     {"right_eye", 3}};
    for (const auto& [name, lost] : expectedLost) {
        SCOPED_TRACE(name);
        const RegionProblem problem(c.set, c.region(name), c.set, c.region(name));
        const auto groups = problem.indistinguishableExpressions(fm::fec::Side::Source);
        std::vector<bool> later(problem.source().expressions.size(), false);
        int expectedLater = 0;
        for (const auto& g : groups) {
            for (std::size_t k = 1; k < g.size(); ++k) {
                later[static_cast<std::size_t>(g[k])] = true;
                ++expectedLater;
            }
        }
        EXPECT_EQ(expectedLater, lost);
        const auto e = problem.evaluate(zeroRadii());
        EXPECT_EQ(e.parts.m1, static_cast<int>(later.size()));
        EXPECT_EQ(e.parts.nRestored, e.parts.m1 - lost);
        EXPECT_EQ(e.parts.m2, e.parts.m1 - lost);
        EXPECT_EQ(e.parts.failedForward, 0);
        for (std::size_t j = 0; j < later.size(); ++j) {
            EXPECT_EQ(e.reconstructed[j] == static_cast<int>(j), !later[j])
                << problem.source().expressionLabels[j];
        }
    }
}

// Why they collide, case 1: the distance memberships have plateaus (subtle up to n = 0.2).
// Jaw drop moves the lower lip far more than FAP5 (raise bottom mid-lip) does, so with the
// per-vertex normalisation every intensity of FAP5 stays below 0.2: all four are "subtle",
// in the same direction, and the direction functions ignore magnitude.
TEST(Candide3SelfMapping, SmallUnitsBesideJawDropSitOnTheSubtlePlateau) {
    const Face& c = candide();
    const RegionProblem problem(c.set, c.region("mouth"), c.set, c.region("mouth"));
    EXPECT_EQ(groupOf(problem, "FAP5_raise_b_midlip@0.05"),
              (std::set<std::string>{"FAP5_raise_b_midlip@0.05", "FAP5_raise_b_midlip@0.1",
                                     "FAP5_raise_b_midlip@0.15", "FAP5_raise_b_midlip@0.2"}));
    EXPECT_EQ(groupOf(problem, "AUV11_jaw_drop@1"), std::set<std::string>{});
    const auto& labels = problem.source().expressionLabels;
    const auto& list = problem.source().expressions;
    const auto fap5 = std::find(labels.begin(), labels.end(), "FAP5_raise_b_midlip@0.2");
    ASSERT_NE(fap5, labels.end());
    const fm::Expression& strongest = c.set.expressions[static_cast<std::size_t>(
        list[static_cast<std::size_t>(fap5 - labels.begin())])];
    int moved = 0;
    for (int v : problem.source().activeVertices) {
        const double d = (strongest.positions.row(v) - c.set.neutral.row(v)).head<2>().norm();
        if (d <= problem.source().noiseThreshold) {
            continue;
        }
        ++moved;
        double largest = 0.0;
        for (int e : list) {
            largest =
                std::max(largest, (c.set.expressions[static_cast<std::size_t>(e)].positions.row(v) -
                                   c.set.neutral.row(v))
                                      .head<2>()
                                      .norm());
        }
        EXPECT_LE(d / largest, 0.2) << "vertex " << v;
    }
    EXPECT_GT(moved, 0);
}

// Why they collide, case 2: vertices whose descriptors s_i are identical share a row of W
// whatever the parameters. CANDIDE's inner and outer lip corner (and other inner/outer lip
// pairs) sit on the same plateaus of the position functions and can make the same
// movements, so FAP6 (inner corner) and FAP53 (outer corner) look the same.
TEST(Candide3SelfMapping, InnerAndOuterLipUnitsMoveIndistinguishableVertices) {
    const Face& c = candide();
    const RegionProblem problem(c.set, c.region("mouth"), c.set, c.region("mouth"));
    EXPECT_EQ(groupOf(problem, "FAP6_stretch_l_cornerlip@0.02"),
              (std::set<std::string>{
                  "FAP6_stretch_l_cornerlip@0.02", "FAP6_stretch_l_cornerlip@0.04",
                  "FAP53_stretch_l_cornerlip_o@0.02", "FAP53_stretch_l_cornerlip_o@0.04"}));
    EXPECT_EQ(
        groupOf(problem, "FAP12_raise_l_cornerlip@0.05").count("FAP59_raise_l_cornerlip_o@0.05"),
        1u);
    const auto e = problem.evaluate(zeroRadii(), true);
    const auto& s = e.forwardExplanation->sourceDescriptors;
    const auto& active = problem.source().activeVertices;
    auto movedBy = [&](const std::string& label) {
        const auto& labels = problem.source().expressionLabels;
        const auto at = std::find(labels.begin(), labels.end(), label) - labels.begin();
        const fm::Expression& x = c.set.expressions[static_cast<std::size_t>(
            problem.source().expressions[static_cast<std::size_t>(at)])];
        std::vector<std::size_t> rows;
        for (std::size_t i = 0; i < active.size(); ++i) {
            if ((x.positions.row(active[i]) - c.set.neutral.row(active[i])).head<2>().norm() >
                problem.source().noiseThreshold) {
                rows.push_back(i);
            }
        }
        return rows;
    };
    const auto inner = movedBy("FAP6_stretch_l_cornerlip@0.02");
    const auto outer = movedBy("FAP53_stretch_l_cornerlip_o@0.02");
    ASSERT_EQ(inner.size(), 1u);
    ASSERT_EQ(outer.size(), 1u);
    EXPECT_NE(active[inner[0]], active[outer[0]]);  // different vertices...
    EXPECT_EQ(s.row(static_cast<Eigen::Index>(inner[0])),
              s.row(static_cast<Eigen::Index>(outer[0])));  // ...alike
}

// Why they collide, case 3 (eyes): eyes closed and lid tightener at a quarter move the same
// lid vertices the same way by a small fraction of their largest movement.
TEST(Candide3SelfMapping, EyesClosedAndLidTightenerAtAQuarterAreAlike) {
    const Face& c = candide();
    for (const char* eye : {"left_eye", "right_eye"}) {
        const RegionProblem problem(c.set, c.region(eye), c.set, c.region(eye));
        EXPECT_EQ(groupOf(problem, "AUV6_eyes_closed@0.25"),
                  (std::set<std::string>{"AUV6_eyes_closed@0.25", "AUV7_lid_tightener@0.25"}));
        EXPECT_EQ(groupOf(problem, "AUV6_eyes_closed@0.5"), std::set<std::string>{});
    }
}

// The documented manual parameters give a non-trivial mapping of CANDIDE-3 onto Waters' face
// in every region the thesis mapped, and the semantically expected muscles where the two faces
// share a movement.
TEST(Candide3ToWaters, ManualParametersMapEveryRegionNonTrivially) {
    const Face& c = candide();
    const Face& w = waters();
    const auto position = MappingParameters::manualDefaults().position();
    for (const char* name : {"mouth", "jaw", "left_eyebrow", "right_eyebrow"}) {
        SCOPED_TRACE(name);
        const RegionProblem problem(c.set, c.region(name), w.set, w.region(name));
        fm::fec::Workspace scratch;
        const auto e = problem.evaluate(position, scratch);
        EXPECT_EQ(problem.fitness(position, scratch), e.parts.fitness);
        EXPECT_GE(e.parts.m2, 5);         // several distinct targets used
        EXPECT_GE(e.parts.nRestored, 3);  // and some expressions come back exactly
        EXPECT_LT(e.parts.failedForward, e.parts.m1);
        EXPECT_LT(e.parts.fitness, 3.0);  // all failed, nothing restored would be 4
        EXPECT_GT(e.parts.fitMap, 0.0);
    }
}

std::string targetOf(const RegionProblem& problem, const fm::fec::RegionEvaluation& e,
                     const std::string& source) {
    const auto& labels = problem.source().expressionLabels;
    const auto at = std::find(labels.begin(), labels.end(), source);
    if (at == labels.end()) {
        return "(no such source expression)";
    }
    const int t = e.forward.target[static_cast<std::size_t>(at - labels.begin())];
    return t < 0 ? "failed" : problem.target().expressionLabels[static_cast<std::size_t>(t)];
}

TEST(Candide3ToWaters, ManualParametersPickTheMatchingMuscles) {
    const Face& c = candide();
    const Face& w = waters();
    const auto position = MappingParameters::manualDefaults().position();
    const RegionProblem jaw(c.set, c.region("jaw"), w.set, w.region("jaw"));
    const auto j = jaw.evaluate(position);
    EXPECT_EQ(targetOf(jaw, j, "AUV11_jaw_drop@0.5"), "jaw_rotation@0.5");
    EXPECT_EQ(targetOf(jaw, j, "FAP3_open_jaw@1"), "jaw_rotation@1");
    // CANDIDE's left is the subject's left; Waters names its muscles from the viewer's side.
    const RegionProblem brow(c.set, c.region("left_eyebrow"), w.set, w.region("left_eyebrow"));
    const auto b = brow.evaluate(position);
    EXPECT_EQ(targetOf(brow, b, "AUV5_outer_brow_raiser@1"), "Right_Frontalis_Major@1");
    EXPECT_EQ(targetOf(brow, b, "AUV3_brow_lowerer@1").rfind("Right_Lateral_Corigator", 0), 0u);
    const RegionProblem mouth(c.set, c.region("mouth"), w.set, w.region("mouth"));
    const auto m = mouth.evaluate(position);
    EXPECT_EQ(targetOf(mouth, m, "AUV11_jaw_drop@0.5").rfind("jaw_rotation", 0), 0u);
    EXPECT_NE(targetOf(mouth, m, "AUV14_lip_corner_depressor@1").find("Angular_Depressor"),
              std::string::npos);
}

// The two readings of A_added (mapping_options.hpp): per row they are the positive and the
// negative part of the same direction error, so they add up to the undivided A, and they
// differ by the difference of the direction masses.
TEST(Candide3ToWaters, BothReadingsOfAddedMovementSplitTheDirectionError) {
    const Face& c = candide();
    const Face& w = waters();
    const auto position = MappingParameters::manualDefaults().position();
    fm::fec::MappingOptions literal;
    literal.addedMovement = fm::fec::AddedMovement::LiteralFormula;
    for (const char* name : {"jaw", "left_eyebrow"}) {
        SCOPED_TRACE(name);
        const RegionProblem spec(c.set, c.region(name), w.set, w.region(name));
        const RegionProblem formula(c.set, c.region(name), w.set, w.region(name), literal);
        const auto a = spec.evaluate(position, true);
        const auto b = formula.evaluate(position, true);
        const auto& xa = *a.forwardExplanation;
        const auto& xb = *b.forwardExplanation;
        ASSERT_EQ(xa.selections.size(), xb.selections.size());
        const double C = static_cast<double>(xa.centres.rows());
        int rowsThatDiffer = 0;
        for (std::size_t e = 0; e < xa.selections.size(); ++e) {
            const auto& sa = xa.selections[e];
            const auto& sb = xb.selections[e];
            ASSERT_EQ(sa.addedMovement.size(), sb.addedMovement.size());
            for (Eigen::Index r = 0; r < sa.addedMovement.size(); ++r) {
                // Both see the same EPTS; only the split of A differs.
                ASSERT_EQ(sa.errorPoints(r, 0), sb.errorPoints(r, 0));
                const double whole = sa.errorPoints(r, 0) * C;
                EXPECT_NEAR(sa.addedMovement[r] + sb.addedMovement[r], whole, 1e-9 * (1 + whole));
                EXPECT_GE(sb.addedMovement[r], 0.0);
                rowsThatDiffer += std::abs(sa.addedMovement[r] - sb.addedMovement[r]) > 1e-9;
            }
        }
        EXPECT_GT(rowsThatDiffer, 0);
        // The fast path (which defers rows by a lower bound of A_added) agrees with the
        // explained one under the literal reading too.
        fm::fec::Workspace scratch;
        EXPECT_EQ(formula.fitness(position, scratch), b.parts.fitness);
        EXPECT_EQ(formula.evaluate(position, scratch).forward.target, b.forward.target);
    }
}

}  // namespace
