// Static weights, selection, reflexive fitness and invariances of the mapping engine
// (ALGORITHM.md §3-§6) on faces small enough to compute by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <thread>

#include "facemap/core/error.hpp"
#include "facemap/fec/analysis.hpp"
#include "facemap/fec/region_problem.hpp"
#include "synthetic_faces.hpp"

namespace {

using fm::fec::MappingParameters;
using fm::fec::RegionProblem;
using fm::fec::RowMatrix;
using fm::fec::Workspace;
using fm::test::makeExpressionSet;
using fm::test::makeRegion;
using V = Eigen::Vector3d;

RowMatrix rows(int n, int d, std::initializer_list<double> values) {
    RowMatrix m(n, d);
    auto it = values.begin();
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < d; ++k) {
            m(i, k) = *it++;
        }
    }
    return m;
}

std::array<double, 32> uniformPosition(double weight, double staticRadius, double dynamicRadius) {
    MappingParameters p;
    p.forward.weights.fill(weight);
    p.forward.staticRadius = staticRadius;
    p.forward.dynamicRadius = dynamicRadius;
    p.backward = p.forward;
    return p.position();
}

// ---- W (§3 steps 4-5) ----

TEST(StaticWeights, FourthPowerOfTheNormalisedDistanceOverBothFaces) {
    // 1-D descriptors: source {0, 3}, target {1, 2}; centres 1 and 2.
    const auto w =
        fm::fec::staticWeights(rows(2, 1, {0, 3}), rows(2, 1, {1, 2}), rows(2, 1, {1, 2}));
    // Centre 1: distances source {1, 2}, target {0, 1}: min 0, max 2 over both faces, so
    // l = source {1/16, 0}, target {1, 1/16}; columns normalised within each face.
    EXPECT_DOUBLE_EQ(w.source(0, 0), 1.0);
    EXPECT_DOUBLE_EQ(w.source(1, 0), 0.0);
    EXPECT_DOUBLE_EQ(w.target(0, 0), 16.0 / 17.0);
    EXPECT_DOUBLE_EQ(w.target(1, 0), 1.0 / 17.0);
    // Centre 2 mirrors it.
    EXPECT_DOUBLE_EQ(w.source(0, 1), 0.0);
    EXPECT_DOUBLE_EQ(w.source(1, 1), 1.0);
    EXPECT_DOUBLE_EQ(w.target(0, 1), 1.0 / 17.0);
    EXPECT_DOUBLE_EQ(w.target(1, 1), 16.0 / 17.0);
}

TEST(StaticWeights, AColumnThatSumsToZeroBecomesUniform) {
    // Both source rows are at the largest distance from the centre: l = 0, sum 0 -> 1/2.
    const auto w = fm::fec::staticWeights(rows(2, 1, {5, -5}), rows(2, 1, {0, 1}), rows(1, 1, {0}));
    EXPECT_EQ(w.source(0, 0), 0.5);
    EXPECT_EQ(w.source(1, 0), 0.5);
    const double l = std::pow(1.0 - 1.0 / 5.0, 4);  // target row at distance 1 of max 5
    EXPECT_DOUBLE_EQ(w.target(0, 0), 1.0 / (1.0 + l));
    EXPECT_DOUBLE_EQ(w.target(1, 0), l / (1.0 + l));
}

TEST(StaticWeights, EquidistantRowsHaveFullWeight) {
    const auto w =
        fm::fec::staticWeights(rows(1, 2, {1, 0}), rows(2, 2, {-1, 0, 0, 1}), rows(1, 2, {0, 0}));
    EXPECT_EQ(w.source(0, 0), 1.0);  // max == min: l = 1
    EXPECT_EQ(w.target(0, 0), 0.5);
    EXPECT_EQ(w.target(1, 0), 0.5);
}

// ---- A two-face example computed by hand (§4) ----
//
// Each face has one labelled vertex (and one unlabelled far away), so C = 1 and W = [1]:
// WDYN is the vertex's own 11 memberships. Source: a0 up by 1 (n = 1), a1 right by 0.5
// (n = 0.5). Target: b0 up by 2 (n = 1), b1 at 45 degrees by 1 (n = 0.5), b2 left by 2.
// Direction columns (up, down, left, right, up-left, up-right, down-left, down-right):
//   a0 = b0 = (1, 0, 0, 0, 1/3, 1/3, 0, 0), extreme
//   a1 = (0, 0, 0, 1, 0, 1/3, 0, 1/3), moderate;  b1 = (1/3, 0, 0, 1/3, 0, 1, 0, 0), moderate
//   b2 = (0, 0, 1, 0, 1/3, 0, 1/3, 0), extreme
// so every expression's direction mass is 5/3 and its total mass 8/3.

struct TwoFaces {
    fm::ExpressionSet source;
    fm::ExpressionSet target;
};

TwoFaces twoFaces() {
    fm::Positions neutral(2, 3);
    neutral << 0, 0, 0, 5, 5, 0;
    TwoFaces f;
    f.source = makeExpressionSet("a", neutral,
                                 {{"a0", {{0, V(0, 1, 0)}}}, {"a1", {{0, V(0.5, 0, 0)}}}}, {1.0});
    const double s = std::sqrt(0.5);
    f.target = makeExpressionSet(
        "b", neutral,
        {{"b0", {{0, V(0, 2, 0)}}}, {"b1", {{0, V(s, s, 0)}}}, {"b2", {{0, V(-2, 0, 0)}}}}, {1.0});
    return f;
}

TEST(TwoFaceExample, ErrorPointsAndAddedMovementAreTheHandValues) {
    const TwoFaces f = twoFaces();
    const RegionProblem problem(f.source, makeRegion("mouth", {0}), f.target,
                                makeRegion("mouth", {0}));
    const auto position = uniformPosition(1.0, 0.0, 0.0);
    const auto e = problem.evaluate(position, true);
    ASSERT_TRUE(e.forwardExplanation.has_value());
    const auto& x = *e.forwardExplanation;
    EXPECT_EQ(x.centres.rows(), 1);
    EXPECT_EQ(x.sourceWeights(0, 0), 1.0);
    EXPECT_EQ(x.targetWeights(0, 0), 1.0);
    const double expectedA[2][3] = {{0.0, 2.0, 8.0 / 3.0}, {8.0 / 3.0, 2.0, 10.0 / 3.0}};
    const double expectedM[2][3] = {{0.0, 2.0, 0.0}, {2.0, 0.0, 2.0}};
    const double expectedAdded[2][3] = {{0.0, 1.0, 4.0 / 3.0}, {4.0 / 3.0, 1.0, 5.0 / 3.0}};
    for (int a = 0; a < 2; ++a) {
        const auto& sel = x.selections[static_cast<std::size_t>(a)];
        for (int b = 0; b < 3; ++b) {
            EXPECT_NEAR(sel.errorPoints(b, 0), expectedA[a][b], 1e-14) << a << "," << b;
            EXPECT_NEAR(sel.errorPoints(b, 1), expectedM[a][b], 1e-14) << a << "," << b;
            EXPECT_NEAR(sel.addedMovement[b], expectedAdded[a][b], 1e-14) << a << "," << b;
            EXPECT_NEAR(sel.rejectionBound[b], 8.0 / 3.0, 1e-14);  // neutral: sum|WDYNa| / C
        }
    }
    // Neutral criterion (the mouth's): a0 -> b0 (A + M = 0), a1 -> b1 (2 < 8/3).
    EXPECT_EQ(e.forward.target, (std::vector<int>{0, 1}));
    EXPECT_TRUE(x.selections[0].passed[0]);
    EXPECT_FALSE(x.selections[0].passed[1]);  // 4 >= 8/3
    EXPECT_FALSE(x.selections[1].passed[0]);
    EXPECT_TRUE(x.selections[1].passed[1]);
    EXPECT_FALSE(x.selections[1].passed[2]);
    // Backward b0 -> a0 and b1 -> a1 restore both: fitness 0.
    EXPECT_EQ(e.backward.target[0], 0);
    EXPECT_EQ(e.backward.target[1], 1);
    EXPECT_EQ(e.parts.m1, 2);
    EXPECT_EQ(e.parts.m2, 2);
    EXPECT_EQ(e.parts.nRestored, 2);
    EXPECT_EQ(e.parts.nEb, 3);
    EXPECT_EQ(e.parts.fitness, 0.0);
    EXPECT_EQ(e.parts.fitLostLowerBound, 0.0);
}

TEST(TwoFaceExample, TheAngleCriterionRejectsAddedMovement) {
    // Angle (theta_A = 0.5): a row fails if A_added > 0.5 * 5/3. a0 keeps only b0; every
    // row of a1 adds at least 1: a1 fails. Backward b1 and b2 fail the same way.
    const TwoFaces f = twoFaces();
    const RegionProblem problem(f.source, makeRegion("jaw", {0}), f.target, makeRegion("jaw", {0}));
    EXPECT_EQ(problem.criterion(), fm::fec::RejectionCriterion::Angle);
    const auto position = uniformPosition(1.0, 0.0, 0.0);
    const auto e = problem.evaluate(position, true);
    EXPECT_EQ(e.forward.target, (std::vector<int>{0, -1}));
    EXPECT_EQ(e.backward.target, (std::vector<int>{0, -1, -1}));
    EXPECT_NEAR(e.forwardExplanation->selections[0].rejectionBound[1], 5.0 / 6.0, 1e-15);
    EXPECT_EQ(e.parts.failedForward, 1);
    EXPECT_EQ(e.parts.failedBackward, 2);
    // fit_map: a0 exact, a1 reconstructs the neutral face: |d| / max d = 0.5; mean 0.25.
    EXPECT_NEAR(e.parts.fitMap, 0.25, 1e-15);
    EXPECT_EQ(e.parts.fitRestored, 0.5);
    EXPECT_EQ(e.parts.fitLost, 0.5);
    EXPECT_NEAR(e.parts.fitness, 1.75, 1e-15);
    EXPECT_NEAR(e.parts.vertexErrorMean, 0.25, 1e-15);
    EXPECT_EQ(e.parts.vertexErrorStd, 0.0);  // one vertex
    Workspace scratch;
    EXPECT_EQ(problem.fitness(position, scratch), e.parts.fitness);

    // fit_map_failed = skip leaves the failure out of fit_map (and so rewards it).
    fm::fec::MappingOptions skip;
    skip.fitMapFailed = fm::fec::FailedMappingCost::Skip;
    const RegionProblem skipping(f.source, makeRegion("jaw", {0}), f.target, makeRegion("jaw", {0}),
                                 skip);
    EXPECT_EQ(skipping.evaluate(position).parts.fitness, 1.5);
}

// ---- Self-mapping ----

TEST(SelfMapping, ZeroRadiiRestoreEveryDistinctExpression) {
    const fm::ExpressionSet grid = fm::test::gridFace();
    const fm::Region all = makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6, 7, 8});
    for (const char* region : {"mouth", "jaw"}) {  // neutral and angle criteria
        fm::Region r = all;
        r.name = region;
        const RegionProblem problem(grid, r, grid, r);
        EXPECT_EQ(problem.source().activeVertices.size(), 8u);  // vertex 4 moves only in Z
        EXPECT_EQ(problem.source().expressions.size(), 20u);
        const auto e = problem.evaluate(uniformPosition(1.0, 0.0, 0.0));
        EXPECT_EQ(e.parts.m1, 20) << region;
        EXPECT_EQ(e.parts.nRestored, e.parts.m1) << region;
        EXPECT_EQ(e.parts.m2, e.parts.m1) << region;
        EXPECT_EQ(e.parts.fitness, 0.0) << region;
        for (int j = 0; j < 20; ++j) {
            EXPECT_EQ(e.forward.target[static_cast<std::size_t>(j)], j);
        }
    }
}

TEST(SelfMapping, RegionWideDistanceNormalisationMergesTheIntensitiesOfASmallMovement) {
    // v0 moves by at most 0.1, v1 by 10: normalised by the region's largest movement, all
    // four intensities of "small" are subtle (n <= 0.01) and collide; per vertex they do not.
    fm::Positions neutral(3, 3);
    neutral << 0, 0, 0, 1, 0, 0, 0, 1, 0;
    const auto set = makeExpressionSet(
        "two", neutral, {{"small", {{0, V(0, 0.1, 0)}}}, {"large", {{1, V(10, 0, 0)}}}});
    const fm::Region region = makeRegion("mouth", {0, 1, 2});
    const auto position = uniformPosition(1.0, 0.0, 0.0);
    const RegionProblem perVertex(set, region, set, region);
    EXPECT_EQ(perVertex.evaluate(position).parts.nRestored, 8);
    fm::fec::MappingOptions regionWide;
    regionWide.distanceNormalisation = fm::fec::DistanceNormalisation::Region;
    const auto e = RegionProblem(set, region, set, region, regionWide).evaluate(position);
    EXPECT_EQ(e.parts.nRestored, 5);  // "small" restores only its first intensity
    EXPECT_EQ(e.forward.target[1], 0);
    EXPECT_EQ(e.forward.target[3], 0);
}

// ---- Invariances ----

fm::ExpressionSet transformed(const fm::ExpressionSet& set, double scale, const V& shift) {
    fm::ExpressionSet out = set;
    auto apply = [&](fm::Positions& p) {
        p = (p.array() * scale).matrix();
        p.rowwise() += shift.transpose();
    };
    apply(out.neutral);
    for (auto& e : out.expressions) {
        apply(e.positions);
    }
    return out;
}

fm::ExpressionSet renumbered(const fm::ExpressionSet& set, const std::vector<int>& newIdOfOld) {
    fm::ExpressionSet out = set;
    for (std::size_t old = 0; old < newIdOfOld.size(); ++old) {
        out.neutral.row(newIdOfOld[old]) = set.neutral.row(static_cast<Eigen::Index>(old));
        for (std::size_t e = 0; e < set.expressions.size(); ++e) {
            out.expressions[e].positions.row(newIdOfOld[old]) =
                set.expressions[e].positions.row(static_cast<Eigen::Index>(old));
        }
    }
    return out;
}

// A second face unlike the grid, so the mapping is not trivial.
fm::ExpressionSet fanFace() {
    fm::Positions neutral(7, 3);
    for (int i = 0; i < 7; ++i) {
        const double a = 0.4 + 0.37 * i;
        neutral.row(i) << 2 * std::cos(a), 1.5 * std::sin(a), 0.05 * i;
    }
    return makeExpressionSet(
        "fan", neutral,
        {{"lift", {{0, V(0, 0.5, 0)}, {1, V(0.05, 0.45, 0)}, {2, V(0, 0.2, 0)}}},
         {"pull_right", {{4, V(0.6, 0.1, 0)}, {5, V(0.5, 0, 0)}}},
         {"sag", {{2, V(0, -0.3, 0)}, {3, V(0.02, -0.4, 0)}, {6, V(-0.1, -0.3, 0.1)}}}});
}

void expectSameParts(const fm::fec::FitnessParts& a, const fm::fec::FitnessParts& b,
                     double tolerance) {
    EXPECT_EQ(a.m1, b.m1);
    EXPECT_EQ(a.m2, b.m2);
    EXPECT_EQ(a.nRestored, b.nRestored);
    EXPECT_EQ(a.nEb, b.nEb);
    EXPECT_EQ(a.failedForward, b.failedForward);
    EXPECT_EQ(a.failedBackward, b.failedBackward);
    EXPECT_NEAR(a.fitness, b.fitness, tolerance);
    EXPECT_NEAR(a.fitMap, b.fitMap, tolerance);
    EXPECT_NEAR(a.fitRestored, b.fitRestored, tolerance);
    EXPECT_NEAR(a.fitLost, b.fitLost, tolerance);
    EXPECT_NEAR(a.vertexErrorMean, b.vertexErrorMean, tolerance);
    EXPECT_NEAR(a.vertexErrorStd, b.vertexErrorStd, tolerance);
}

std::vector<std::array<double, 32>> samplePositions() {
    std::vector<std::array<double, 32>> positions{uniformPosition(1.0, 0.0, 0.0),
                                                  uniformPosition(1.0, 0.5, 0.25),
                                                  MappingParameters::manualDefaults().position()};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> weight(-1.0, 1.0);
    std::uniform_real_distribution<double> radius(0.0, 1.5);
    for (int n = 0; n < 5; ++n) {
        std::array<double, 32> p{};
        for (int k = 0; k < 32; ++k) {
            p[static_cast<std::size_t>(k)] = (k % 16) >= 14 ? radius(rng) : weight(rng);
        }
        positions.push_back(p);
    }
    return positions;
}

TEST(Invariance, UniformScalingOfEitherFaceChangesNoFitnessPart) {
    const auto grid = fm::test::gridFace();
    const auto fan = fanFace();
    const fm::Region gridRegion = makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6, 7, 8});
    const fm::Region fanRegion = makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6});
    const RegionProblem original(grid, gridRegion, fan, fanRegion);
    // Powers of two scale every intermediate value exactly: identical bits.
    const RegionProblem sourceTimesFour(transformed(grid, 4.0, V::Zero()), gridRegion, fan,
                                        fanRegion);
    const RegionProblem targetHalved(grid, gridRegion, transformed(fan, 0.5, V::Zero()), fanRegion);
    // Any other factor and a shift: equal up to round-off.
    const RegionProblem targetScaled(grid, gridRegion, transformed(fan, 3.7, V(1, -2, 0.5)),
                                     fanRegion);
    const RegionProblem sourceScaled(transformed(grid, 0.013, V(10, 0, 0)), gridRegion, fan,
                                     fanRegion);
    int nonTrivial = 0;
    for (const auto& p : samplePositions()) {
        const auto a = original.evaluate(p).parts;
        nonTrivial += a.nRestored > 0 && a.m2 > 1;
        {
            SCOPED_TRACE("source x 4");
            expectSameParts(a, sourceTimesFour.evaluate(p).parts, 0.0);
        }
        {
            SCOPED_TRACE("target x 0.5");
            expectSameParts(a, targetHalved.evaluate(p).parts, 0.0);
        }
        {
            SCOPED_TRACE("target x 3.7 + shift");
            expectSameParts(a, targetScaled.evaluate(p).parts, 1e-12);
        }
        {
            SCOPED_TRACE("source x 0.013 + shift");
            expectSameParts(a, sourceScaled.evaluate(p).parts, 1e-12);
        }
    }
    EXPECT_GE(nonTrivial, 2);  // the comparison is between real mappings
}

TEST(Invariance, RenumberingTheVerticesChangesNoFitnessPart) {
    const auto grid = fm::test::gridFace();
    const auto fan = fanFace();
    const std::vector<int> gridPermutation{5, 8, 0, 3, 7, 1, 6, 2, 4};
    const std::vector<int> fanPermutation{3, 6, 1, 0, 5, 2, 4};
    auto regionOf = [](const std::vector<int>& permutation, int count) {
        std::vector<int> ids;
        for (int old = 0; old < count; ++old) {
            ids.push_back(permutation[static_cast<std::size_t>(old)]);
        }
        return makeRegion("jaw", ids);
    };
    const RegionProblem original(grid, regionOf({0, 1, 2, 3, 4, 5, 6, 7, 8}, 9), fan,
                                 regionOf({0, 1, 2, 3, 4, 5, 6}, 7));
    const RegionProblem moved(renumbered(grid, gridPermutation), regionOf(gridPermutation, 9),
                              renumbered(fan, fanPermutation), regionOf(fanPermutation, 7));
    for (const auto& p : samplePositions()) {
        const auto a = original.evaluate(p);
        const auto b = moved.evaluate(p);
        expectSameParts(a.parts, b.parts, 0.0);
        EXPECT_EQ(a.forward.target, b.forward.target);
        EXPECT_EQ(a.backward.target, b.backward.target);
    }
}

// ---- The hot path ----

TEST(Fitness, EqualsTheFullEvaluationAndReusesItsWorkspace) {
    const auto grid = fm::test::gridFace();
    const auto fan = fanFace();
    const RegionProblem problem(grid, makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6, 7, 8}), fan,
                                makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6}));
    Workspace scratch;
    for (const auto& p : samplePositions()) {
        const double expected = problem.evaluate(p).parts.fitness;
        EXPECT_EQ(problem.fitness(p, scratch), expected);
        EXPECT_EQ(problem.fitness(p, scratch), expected);  // a used workspace changes nothing
    }
}

TEST(Fitness, ANegativeRadiusIsEvaluatedAsZero) {
    const auto grid = fm::test::gridFace();
    const auto fan = fanFace();
    const RegionProblem problem(grid, makeRegion("jaw", {0, 1, 2, 3, 4, 5, 6, 7, 8}), fan,
                                makeRegion("jaw", {0, 1, 2, 3, 4, 5, 6}));
    Workspace scratch;
    EXPECT_EQ(problem.fitness(uniformPosition(0.7, -0.4, -2.0), scratch),
              problem.fitness(uniformPosition(0.7, 0.0, 0.0), scratch));
}

TEST(Fitness, ThreadsWithTheirOwnWorkspacesAgreeWithOneThread) {
    const auto grid = fm::test::gridFace();
    const auto fan = fanFace();
    const RegionProblem problem(grid, makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6, 7, 8}), fan,
                                makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6}));
    const auto positions = samplePositions();
    std::vector<double> sequential;
    Workspace scratch;
    for (const auto& p : positions) {
        sequential.push_back(problem.fitness(p, scratch));
    }
    std::vector<double> parallel(positions.size() * 2);
    auto work = [&](int thread) {
        Workspace own;
        for (int repeat = 0; repeat < 20; ++repeat) {
            for (std::size_t k = 0; k < positions.size(); ++k) {
                parallel[2 * k + static_cast<std::size_t>(thread)] =
                    problem.fitness(positions[k], own);
            }
        }
    };
    std::thread t0(work, 0);
    std::thread t1(work, 1);
    t0.join();
    t1.join();
    for (std::size_t k = 0; k < positions.size(); ++k) {
        EXPECT_EQ(parallel[2 * k], sequential[k]);
        EXPECT_EQ(parallel[2 * k + 1], sequential[k]);
    }
}

TEST(Fitness, RefusesAPositionOfTheWrongSizeOrNotFinite) {
    const auto grid = fm::test::gridFace();
    const RegionProblem problem(grid, makeRegion("mouth", {0, 1, 2}), grid,
                                makeRegion("mouth", {0, 1, 2}));
    Workspace scratch;
    std::vector<double> shortPosition(31, 1.0);
    EXPECT_THROW((void)problem.fitness(shortPosition, scratch), fm::Error);
    auto p = uniformPosition(1.0, 0.5, 0.5);
    p[20] = std::nan("");
    EXPECT_THROW((void)problem.fitness(p, scratch), fm::Error);
}

// ---- Errors ----

TEST(RegionProblemErrors, NameWhatIsWrong) {
    const auto grid = fm::test::gridFace();
    const fm::Region good = makeRegion("mouth", {0, 1, 2});
    auto messageOf = [](const auto& build) {
        try {
            build();
        } catch (const fm::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(messageOf([&] {
                  RegionProblem(grid, makeRegion("mouth", {}), grid, good);
              }).find("has no vertices"),
              std::string::npos);
    EXPECT_NE(messageOf([&] {
                  RegionProblem(grid, good, grid, makeRegion("mouth", {4}));
              }).find("moves more than the noise threshold"),
              std::string::npos);
    EXPECT_NE(messageOf([&] {
                  RegionProblem(grid, makeRegion("mouth", {0, 12}), grid, good);
              }).find("vertex 12"),
              std::string::npos);
    fm::ExpressionSet broken = grid;
    broken.expressions[3].positions.conservativeResize(8, 3);
    EXPECT_NE(messageOf([&] { RegionProblem(broken, good, grid, good); }).find("8 vertices"),
              std::string::npos);
    fm::ExpressionSet empty = grid;
    empty.expressions.clear();
    EXPECT_NE(messageOf([&] { RegionProblem(grid, good, empty, good); }).find("no expressions"),
              std::string::npos);
}

TEST(RegionProblemErrors, AbsoluteNoiseFloorDiscardsSmallMovements) {
    const auto grid = fm::test::gridFace();
    const fm::Region all = makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6, 7, 8});
    fm::fec::MappingOptions options;
    options.sourceNoise.absoluteFloor = 0.95;  // v8 (0.95) is not above it: inactive
    const RegionProblem problem(grid, all, grid, all, options);
    // v0, v3, v5, v6, v7 move more than 0.95, listed by neutral x, then y.
    EXPECT_EQ(problem.source().activeVertices, (std::vector<int>{0, 3, 6, 7, 5}));
    EXPECT_EQ(problem.target().activeVertices.size(), 8u);
}

}  // namespace
