// The 17 membership functions of ALGORITHM.md §2, at and between their breakpoints.

#include <gtest/gtest.h>

#include <cmath>

#include "facemap/core/error.hpp"
#include "facemap/fec/membership.hpp"

namespace {

using fm::fec::MembershipOptions;

TEST(Trapezoid, IsZeroRisingOneFallingZero) {
    const fm::fec::Trapezoid t{1.0, 2.0, 4.0, 8.0};
    EXPECT_EQ(t(0.0), 0.0);
    EXPECT_EQ(t(1.0), 0.0);  // a
    EXPECT_EQ(t(1.5), 0.5);  // halfway up
    EXPECT_EQ(t(2.0), 1.0);  // b
    EXPECT_EQ(t(3.0), 1.0);  // plateau
    EXPECT_EQ(t(4.0), 1.0);  // c
    EXPECT_EQ(t(6.0), 0.5);  // halfway down
    EXPECT_EQ(t(7.0), 0.25);
    EXPECT_EQ(t(8.0), 0.0);  // d
    EXPECT_EQ(t(9.0), 0.0);
}

TEST(Trapezoid, AStepBelongsToThePlateau) {
    const fm::fec::Trapezoid step{1.0, 1.0, 2.0, 2.0};
    EXPECT_EQ(step(0.999), 0.0);
    EXPECT_EQ(step(1.0), 1.0);
    EXPECT_EQ(step(2.0), 1.0);
    EXPECT_EQ(step(2.001), 0.0);
}

TEST(Trapezoid, ValidationRefusesDisorderNanAndEndlessRamps) {
    EXPECT_THROW((fm::fec::Trapezoid{0, 2, 1, 3}.validate("t")), fm::Error);
    EXPECT_THROW((fm::fec::Trapezoid{0, std::nan(""), 1, 3}.validate("t")), fm::Error);
    EXPECT_THROW((fm::fec::Trapezoid{-fm::fec::kInfinity, 0, 1, 3}.validate("t")), fm::Error);
    EXPECT_NO_THROW(
        (fm::fec::Trapezoid{-fm::fec::kInfinity, -fm::fec::kInfinity, 1, 3}.validate("t")));
    EXPECT_NO_THROW(MembershipOptions{}.validate());
}

TEST(StaticMemberships, LeftCentreRightAtAndBetweenBreakpoints) {
    const MembershipOptions o;
    // left: shoulder to -0.5, falls to 0 at 0.
    EXPECT_EQ(o.left(-1.0), 1.0);
    EXPECT_EQ(o.left(-0.5), 1.0);
    EXPECT_EQ(o.left(-0.25), 0.5);
    EXPECT_EQ(o.left(0.0), 0.0);
    EXPECT_EQ(o.left(1.0), 0.0);
    // centre: (-0.75, -0.25, 0.25, 0.75).
    EXPECT_EQ(o.centre(-1.0), 0.0);
    EXPECT_EQ(o.centre(-0.75), 0.0);
    EXPECT_EQ(o.centre(-0.5), 0.5);
    EXPECT_EQ(o.centre(-0.25), 1.0);
    EXPECT_EQ(o.centre(0.0), 1.0);
    EXPECT_EQ(o.centre(0.25), 1.0);
    EXPECT_EQ(o.centre(0.625), 0.25);
    EXPECT_EQ(o.centre(0.75), 0.0);
    // right: rises from 0, 1 from 0.5 on.
    EXPECT_EQ(o.right(-1.0), 0.0);
    EXPECT_EQ(o.right(0.0), 0.0);
    EXPECT_EQ(o.right(0.125), 0.25);
    EXPECT_EQ(o.right(0.5), 1.0);
    EXPECT_EQ(o.right(1.0), 1.0);
}

TEST(StaticMemberships, VerticalFunctionsReadTheSecondCoordinate) {
    double out[fm::fec::kStaticFunctions];
    fm::fec::staticMemberships(-1.0, 0.25, MembershipOptions{}, out);
    EXPECT_EQ(out[0], 1.0);  // left
    EXPECT_EQ(out[1], 0.0);  // centre
    EXPECT_EQ(out[2], 0.0);  // right
    EXPECT_EQ(out[3], 0.0);  // bottom
    EXPECT_EQ(out[4], 1.0);  // middle
    EXPECT_EQ(out[5], 0.5);  // top
}

TEST(StaticMemberships, NormalisationMapsTheRangeToMinusOnePlusOne) {
    EXPECT_EQ(fm::fec::normaliseToUnitRange(2.0, 2.0, 6.0), -1.0);
    EXPECT_EQ(fm::fec::normaliseToUnitRange(4.0, 2.0, 6.0), 0.0);
    EXPECT_EQ(fm::fec::normaliseToUnitRange(6.0, 2.0, 6.0), 1.0);
    EXPECT_EQ(fm::fec::normaliseToUnitRange(3.0, 3.0, 3.0), 0.0);  // empty range
}

TEST(DirectionMemberships, FullWithin15DegreesZeroFrom60) {
    const MembershipOptions o;
    EXPECT_EQ(fm::fec::directionMembership(90.0, 90.0, o), 1.0);
    EXPECT_EQ(fm::fec::directionMembership(105.0, 90.0, o), 1.0);  // delta 15
    EXPECT_EQ(fm::fec::directionMembership(75.0, 90.0, o), 1.0);
    EXPECT_DOUBLE_EQ(fm::fec::directionMembership(127.5, 90.0, o), 0.5);       // delta 37.5
    EXPECT_DOUBLE_EQ(fm::fec::directionMembership(45.0, 90.0, o), 1.0 / 3.0);  // delta 45
    EXPECT_EQ(fm::fec::directionMembership(150.0, 90.0, o), 0.0);              // delta 60
    EXPECT_EQ(fm::fec::directionMembership(-90.0, 90.0, o), 0.0);
}

TEST(DirectionMemberships, AnglesWrapAround180) {
    const MembershipOptions o;
    EXPECT_EQ(fm::fec::angularDistance(-170.0, 180.0), 10.0);
    EXPECT_EQ(fm::fec::angularDistance(170.0, -170.0), 20.0);
    EXPECT_EQ(fm::fec::directionMembership(-170.0, 180.0, o), 1.0);
    EXPECT_DOUBLE_EQ(fm::fec::directionMembership(-150.0, 180.0, o), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(fm::fec::directionMembership(-150.0, -135.0, o), 1.0);
}

TEST(MovementMemberships, ADiagonalMovementAndItsDistance) {
    double out[fm::fec::kMovementFunctions];
    fm::fec::movementMemberships(1.0, 1.0, 0.3, true, MembershipOptions{}, out);
    // up, down, left, right, up-left, up-right, down-left, down-right
    EXPECT_DOUBLE_EQ(out[0], 1.0 / 3.0);
    EXPECT_EQ(out[1], 0.0);
    EXPECT_EQ(out[2], 0.0);
    EXPECT_DOUBLE_EQ(out[3], 1.0 / 3.0);
    EXPECT_EQ(out[4], 0.0);
    EXPECT_EQ(out[5], 1.0);
    EXPECT_EQ(out[6], 0.0);
    EXPECT_EQ(out[7], 0.0);
    // subtle (-inf, -inf, 0.2, 0.4), moderate (0.2, 0.4, 0.6, 0.8) at n = 0.3: half each.
    EXPECT_DOUBLE_EQ(out[8], 0.5);
    EXPECT_DOUBLE_EQ(out[9], 0.5);
    EXPECT_EQ(out[10], 0.0);
}

TEST(MovementMemberships, DistanceFunctionsAtTheirBreakpoints) {
    const MembershipOptions o;
    EXPECT_EQ(o.subtle(0.0), 1.0);
    EXPECT_EQ(o.subtle(0.2), 1.0);
    EXPECT_EQ(o.subtle(0.4), 0.0);
    EXPECT_EQ(o.moderate(0.2), 0.0);
    EXPECT_EQ(o.moderate(0.4), 1.0);
    EXPECT_EQ(o.moderate(0.6), 1.0);
    EXPECT_DOUBLE_EQ(o.moderate(0.7), 0.5);
    EXPECT_EQ(o.moderate(0.8), 0.0);
    EXPECT_EQ(o.extreme(0.6), 0.0);
    EXPECT_DOUBLE_EQ(o.extreme(0.75), 0.75);
    EXPECT_EQ(o.extreme(0.8), 1.0);
    EXPECT_EQ(o.extreme(1.0), 1.0);
}

TEST(MovementMemberships, NoMovementIsNotASubtleMovement) {
    double out[fm::fec::kMovementFunctions];
    fm::fec::movementMemberships(1e-12, 0.0, 1e-12, false, MembershipOptions{}, out);
    for (double value : out) {
        EXPECT_EQ(value, 0.0);
    }
}

TEST(MovementMemberships, BreakpointsAreOptions) {
    MembershipOptions o;
    o.directionFull = 0.0;
    o.directionZero = 90.0;
    double out[fm::fec::kMovementFunctions];
    fm::fec::movementMemberships(0.0, -2.0, 1.0, true, o, out);  // straight down
    EXPECT_EQ(out[1], 1.0);                                      // down
    EXPECT_DOUBLE_EQ(out[6], 0.5);                               // down-left, delta 45
    EXPECT_EQ(out[3], 0.0);                                      // right, delta 90
    o.directionFull = 100.0;                                     // beyond directionZero
    EXPECT_THROW(o.validate(), fm::Error);
}

}  // namespace
