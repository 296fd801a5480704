// Subtractive clustering (ALGORITHM.md §5) on small sets computed by hand.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "facemap/core/error.hpp"
#include "facemap/fec/subclust.hpp"

namespace {

using fm::fec::ClusterBounds;
using fm::fec::RowMatrix;
using fm::fec::SubclustOptions;
using fm::fec::subtractiveClustering;

RowMatrix column(std::initializer_list<double> values) {
    RowMatrix m(static_cast<Eigen::Index>(values.size()), 1);
    Eigen::Index i = 0;
    for (double v : values) {
        m(i++, 0) = v;
    }
    return m;
}

SubclustOptions unnormalised(double radius) {
    SubclustOptions o;
    o.radius = Eigen::VectorXd::Constant(1, radius);
    o.bounds = ClusterBounds::None;
    return o;
}

TEST(Subclust, NoPointsGiveNoCentres) {
    const auto r = subtractiveClustering(RowMatrix(0, 3), unnormalised(0.5));
    EXPECT_TRUE(r.centreRows.empty());
    EXPECT_EQ(r.centres.rows(), 0);
}

TEST(Subclust, PointsWithoutCoordinatesAllCoincide) {
    const auto r = subtractiveClustering(RowMatrix(3, 0), unnormalised(0.5));
    EXPECT_EQ(r.centreRows, std::vector<int>{0});
    EXPECT_EQ(r.initialPotentials, Eigen::VectorXd::Constant(3, 3.0));
}

TEST(Subclust, OnePointIsItsOwnCentre) {
    const auto r = subtractiveClustering(column({4.25}), unnormalised(0.5));
    ASSERT_EQ(r.centreRows, std::vector<int>{0});
    EXPECT_EQ(r.centres(0, 0), 4.25);
    EXPECT_EQ(r.initialPotentials[0], 1.0);  // its own kernel
    EXPECT_EQ(r.finalPotentials[0], 0.0);
}

TEST(Subclust, TwoNearPointsArePotentialsOfTheGaussianKernel) {
    // d = 0.5, r = 1: P = 1 + exp(-4 * 0.25). The second point after the first centre:
    // P * (1 - exp(-4 (0.5 / 1.25)^2)), ratio 1 - e^-0.64 = 0.4727 is between reject and
    // accept, and 0.4727 + d_min (0.5) < 1: rejected, so one centre.
    const auto r = subtractiveClustering(column({0.0, 0.5}), unnormalised(1.0));
    const double p = 1.0 + std::exp(-1.0);
    EXPECT_NEAR(r.initialPotentials[0], p, 1e-15);
    EXPECT_NEAR(r.initialPotentials[1], p, 1e-15);
    EXPECT_EQ(r.centreRows, std::vector<int>{0});  // equal potentials: the lower index
    EXPECT_EQ(r.finalPotentials[1], 0.0);          // rejected points drop to 0
}

TEST(Subclust, TheMiddleTestAcceptsAPointFarEnoughFromTheCentres) {
    // d = 0.52: ratio 1 - exp(-4 (0.416)^2) = 0.4995 <= accept, and 0.4995 + 0.52 >= 1.
    const auto r = subtractiveClustering(column({0.0, 0.52}), unnormalised(1.0));
    EXPECT_EQ(r.centreRows, (std::vector<int>{0, 1}));
    // Revisions never go below 0: both end at exactly 0.
    EXPECT_EQ(r.finalPotentials, Eigen::VectorXd::Zero(2));
}

TEST(Subclust, DuplicatePointsTieExactlyAndTheFirstWins) {
    const auto r = subtractiveClustering(column({3.0, 0.5, 0.5}), unnormalised(1.0));
    EXPECT_EQ(r.initialPotentials[1], r.initialPotentials[2]);  // bit for bit
    EXPECT_NEAR(r.initialPotentials[1], 2.0 + std::exp(-25.0), 1e-15);
    ASSERT_EQ(r.centreRows, (std::vector<int>{1, 0}));  // 0's ratio ~0.5, d_min 2.5
    EXPECT_EQ(r.finalPotentials[2], 0.0);               // the duplicate is revised away exactly
}

TEST(Subclust, APotentialRatioAboveAcceptIsAlwaysACentre) {
    // d = 0.6: ratio 1 - exp(-4 (0.48)^2) = 0.602 > 0.5.
    const auto r = subtractiveClustering(column({0.0, 0.6}), unnormalised(1.0));
    EXPECT_EQ(r.centreRows, (std::vector<int>{0, 1}));
}

TEST(Subclust, RadiusZeroCountsCoincidentPointsOnly) {
    // Potentials are multiplicities: {2, 2, 1}. Centre 0 (lowest index of the tie) zeroes its
    // duplicate; the single point's ratio 1/2 is not above accept but d_min is infinite.
    const auto r = subtractiveClustering(column({1.0, 1.0, 3.0}), unnormalised(0.0));
    EXPECT_EQ(r.initialPotentials, (Eigen::VectorXd(3) << 2, 2, 1).finished());
    EXPECT_EQ(r.centreRows, (std::vector<int>{0, 2}));
    EXPECT_EQ(r.finalPotentials, Eigen::VectorXd::Zero(3));
    EXPECT_TRUE(r.finalPotentials.allFinite());
}

TEST(Subclust, RadiusZeroStopsAtTheRejectRatio) {
    // Seven coincident points and one apart: ratio 1/7 = 0.143 <= reject 0.15 stops.
    const auto r = subtractiveClustering(column({2, 2, 2, 2, 2, 2, 2, 5}), unnormalised(0.0));
    EXPECT_EQ(r.centreRows, std::vector<int>{0});
    EXPECT_EQ(r.finalPotentials[7], 1.0);  // untouched
    // Six of them: 1/6 = 0.167 goes on to the middle test and is accepted.
    const auto six = subtractiveClustering(column({2, 2, 2, 2, 2, 2, 5}), unnormalised(0.0));
    EXPECT_EQ(six.centreRows, (std::vector<int>{0, 6}));
}

TEST(Subclust, RadiusZeroIsTheLimitOfSmallRadii) {
    const RowMatrix data = column({0.0, 0.001, 0.001, 0.3, 0.0});
    const auto zero = subtractiveClustering(data, unnormalised(0.0));
    for (double r : {1e-6, 1e-9, 1e-200}) {
        const auto small = subtractiveClustering(data, unnormalised(r));
        EXPECT_EQ(small.centreRows, zero.centreRows) << "r = " << r;
        EXPECT_EQ(small.initialPotentials, zero.initialPotentials) << "r = " << r;
    }
    EXPECT_EQ(zero.centreRows, (std::vector<int>{0, 1, 3}));
}

TEST(Subclust, AllPointsEqualGiveOneCentre) {
    RowMatrix data(4, 2);
    data << 1, 2, 1, 2, 1, 2, 1, 2;
    for (double radius : {0.0, 0.5}) {
        SubclustOptions o;  // auto bounds: both columns have zero range
        o.radius = Eigen::VectorXd::Constant(1, radius);
        const auto r = subtractiveClustering(data, o);
        EXPECT_EQ(r.centreRows, std::vector<int>{0});
        EXPECT_EQ(r.initialPotentials, Eigen::VectorXd::Constant(4, 4.0));
        EXPECT_TRUE(r.finalPotentials.allFinite());
    }
}

TEST(Subclust, AConstantColumnChangesNothing) {
    const RowMatrix one = column({0.0, 0.1, 0.15, 0.8, 0.95, 1.0});
    RowMatrix two(6, 2);
    two.col(0) = one.col(0);
    two.col(1).setConstant(7.0);
    SubclustOptions o;
    o.radius = Eigen::VectorXd::Constant(1, 0.3);
    const auto a = subtractiveClustering(one, o);
    const auto b = subtractiveClustering(two, o);
    EXPECT_EQ(a.centreRows, b.centreRows);
    EXPECT_EQ(a.initialPotentials, b.initialPotentials);
    EXPECT_EQ(a.finalPotentials, b.finalPotentials);
    EXPECT_EQ(b.centres(0, 1), 7.0);  // centres are the data rows themselves
    EXPECT_EQ(a.centreRows, (std::vector<int>{1, 4}));
}

TEST(Subclust, AutoBoundsMakeTheResultIndependentOfUnits) {
    const RowMatrix data = column({0.0, 0.1, 0.15, 0.8, 0.95, 1.0});
    const RowMatrix scaled = (data.array() * 8.0 + 3.0).matrix();
    SubclustOptions o;
    o.radius = Eigen::VectorXd::Constant(1, 0.3);
    const auto a = subtractiveClustering(data, o);
    const auto b = subtractiveClustering(scaled, o);
    EXPECT_EQ(a.centreRows, b.centreRows);
    EXPECT_EQ(b.centres(0, 0), scaled(a.centreRows[0], 0));
}

TEST(Subclust, ExplicitBoundsClipToTheUnitBox) {
    // Bounds [0, 1]: -5 and 10 clip to 0 and 1, exactly as if the data held 0 and 1.
    const RowMatrix data = column({-5.0, 0.2, 0.4, 10.0});
    const RowMatrix clipped = column({0.0, 0.2, 0.4, 1.0});
    SubclustOptions o;
    o.radius = Eigen::VectorXd::Constant(1, 0.25);
    o.bounds = ClusterBounds::Explicit;
    o.minimum = Eigen::VectorXd::Constant(1, 0.0);
    o.maximum = Eigen::VectorXd::Constant(1, 1.0);
    const auto a = subtractiveClustering(data, o);
    const auto b = subtractiveClustering(clipped, unnormalised(0.25));
    EXPECT_EQ(a.centreRows, b.centreRows);
    EXPECT_EQ(a.initialPotentials, b.initialPotentials);
    for (std::size_t c = 0; c < a.centreRows.size(); ++c) {  // the original rows, unclipped
        EXPECT_EQ(a.centres(static_cast<Eigen::Index>(c), 0), data(a.centreRows[c], 0));
    }
    // 0.2 first (the densest), then 10 (clipped to 1, far from it).
    ASSERT_GE(a.centreRows.size(), 2u);
    EXPECT_EQ(a.centreRows[0], 1);
    EXPECT_EQ(a.centreRows[1], 3);
    EXPECT_EQ(a.centres(1, 0), 10.0);
    // Hand check of one potential: point 0.2 sees 0 (d 0.2), itself, 0.4 (d 0.2), 1 (d 0.8).
    const double k = std::exp(-4.0 * (0.2 / 0.25) * (0.2 / 0.25));
    const double far = std::exp(-4.0 * (0.8 / 0.25) * (0.8 / 0.25));
    EXPECT_NEAR(a.initialPotentials[1], 1.0 + 2.0 * k + far, 1e-15);
}

TEST(Subclust, AZeroRadiusComponentMakesThatDimensionExact) {
    // Dimension 1 has radius 0: points differing there never see each other.
    RowMatrix data(3, 2);
    data << 0.0, 0.0, 0.01, 0.0, 0.0, 1.0;
    SubclustOptions o;
    o.bounds = ClusterBounds::None;
    o.radius = (Eigen::VectorXd(2) << 1.0, 0.0).finished();
    const auto r = subtractiveClustering(data, o);
    const double k = std::exp(-4.0 * 0.01 * 0.01);
    EXPECT_NEAR(r.initialPotentials[0], 1.0 + k, 1e-15);
    EXPECT_NEAR(r.initialPotentials[1], 1.0 + k, 1e-15);
    EXPECT_EQ(r.initialPotentials[2], 1.0);
    EXPECT_EQ(r.centreRows, (std::vector<int>{0, 2}));
    EXPECT_TRUE(r.finalPotentials.allFinite());
}

TEST(Subclust, ShapeOptionsChangeTheOutcome) {
    // With accept 0.4 the d = 0.5 pair (ratio 0.4727) is accepted outright.
    SubclustOptions o = unnormalised(1.0);
    o.shape.accept = 0.4;
    EXPECT_EQ(subtractiveClustering(column({0.0, 0.5}), o).centreRows, (std::vector<int>{0, 1}));
    // With reject 0.5 it stops instead.
    o = unnormalised(1.0);
    o.shape.reject = 0.5;
    EXPECT_EQ(subtractiveClustering(column({0.0, 0.6}), o).centreRows, (std::vector<int>{0, 1}));
    EXPECT_EQ(subtractiveClustering(column({0.0, 0.5}), o).centreRows, std::vector<int>{0});
    // A larger squash revises more: d = 0.6 with squash 2 gives ratio 1 - e^-0.36 = 0.30,
    // and 0.30 + 0.6 < 1.
    o = unnormalised(1.0);
    o.shape.squash = 2.0;
    EXPECT_EQ(subtractiveClustering(column({0.0, 0.6}), o).centreRows, std::vector<int>{0});
}

TEST(Subclust, TiesGoToTheLowestIndex) {
    // Symmetric points: the two outer ones tie, the middle one wins the first centre.
    const auto r = subtractiveClustering(column({-1.0, 0.0, 1.0, 5.0, 6.0}), unnormalised(1.0));
    EXPECT_EQ(r.centreRows.front(), 1);
    const auto s = subtractiveClustering(column({5.0, 6.0}), unnormalised(0.1));
    EXPECT_EQ(s.centreRows, (std::vector<int>{0, 1}));
}

TEST(Subclust, BadOptionsAreErrorsNotNaN) {
    EXPECT_THROW((void)subtractiveClustering(column({1.0}), unnormalised(-0.1)), fm::Error);
    EXPECT_THROW((void)subtractiveClustering(column({1.0}), unnormalised(std::nan(""))), fm::Error);
    EXPECT_THROW((void)subtractiveClustering(column({std::nan("")}), unnormalised(1.0)), fm::Error);
    SubclustOptions o = unnormalised(1.0);
    o.radius = Eigen::VectorXd::Constant(3, 1.0);
    EXPECT_THROW((void)subtractiveClustering(column({1.0}), o), fm::Error);
    o = unnormalised(1.0);
    o.bounds = ClusterBounds::Explicit;
    o.minimum = Eigen::VectorXd::Constant(1, 2.0);
    o.maximum = Eigen::VectorXd::Constant(1, 1.0);
    EXPECT_THROW((void)subtractiveClustering(column({1.0}), o), fm::Error);
    o = unnormalised(1.0);
    o.shape.squash = 0.0;
    EXPECT_THROW((void)subtractiveClustering(column({1.0}), o), fm::Error);
}

TEST(Subclust, NearestCentreTiesToTheLowerIndex) {
    RowMatrix centres(2, 1);
    centres << 0.0, 2.0;
    EXPECT_EQ(fm::fec::nearestCentre((Eigen::RowVectorXd(1) << 1.0).finished(), centres), 0);
    EXPECT_EQ(fm::fec::nearestCentre((Eigen::RowVectorXd(1) << 1.5).finished(), centres), 1);
}

}  // namespace
