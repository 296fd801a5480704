#include "facemap/fec/membership.hpp"

#include <cmath>

#include "facemap/core/error.hpp"

namespace fm::fec {

double Trapezoid::operator()(double x) const noexcept {
    if (x < b) {
        return x <= a ? 0.0 : (x - a) / (b - a);
    }
    if (x <= c) {
        return 1.0;
    }
    return x >= d ? 0.0 : (d - x) / (d - c);
}

void Trapezoid::validate(const std::string& name) const {
    if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) {
        throw Error::atField("mapping options", name, "a breakpoint is not a number");
    }
    if (!(a <= b && b <= c && c <= d)) {
        throw Error::atField("mapping options", name, "breakpoints must satisfy a <= b <= c <= d");
    }
    // An infinitely long ramp has no value to take; a shoulder is a = b = -inf or c = d = +inf.
    if (a == -kInfinity && b != -kInfinity) {
        throw Error::atField("mapping options", name, "a = -inf needs b = -inf (a shoulder)");
    }
    if (d == kInfinity && c != kInfinity) {
        throw Error::atField("mapping options", name, "d = +inf needs c = +inf (a shoulder)");
    }
    if (a == kInfinity || d == -kInfinity) {
        throw Error::atField("mapping options", name, "the function would be 0 everywhere");
    }
}

void MembershipOptions::validate() const {
    left.validate("memberships.left");
    centre.validate("memberships.centre");
    right.validate("memberships.right");
    bottom.validate("memberships.bottom");
    middle.validate("memberships.middle");
    top.validate("memberships.top");
    subtle.validate("memberships.subtle");
    moderate.validate("memberships.moderate");
    extreme.validate("memberships.extreme");
    if (!(directionFull >= 0.0 && directionFull <= directionZero && directionZero <= 180.0)) {
        throw Error::atField("mapping options", "memberships.direction",
                             "direction breakpoints must satisfy 0 <= full <= zero <= 180");
    }
}

double angularDistance(double degreesA, double degreesB) noexcept {
    return std::abs(std::remainder(degreesA - degreesB, 360.0));
}

double directionMembership(double degrees, double centreDegrees,
                           const MembershipOptions& options) noexcept {
    const double delta = angularDistance(degrees, centreDegrees);
    if (delta <= options.directionFull) {
        return 1.0;
    }
    if (delta >= options.directionZero) {
        return 0.0;
    }
    return (options.directionZero - delta) / (options.directionZero - options.directionFull);
}

double normaliseToUnitRange(double value, double minimum, double maximum) noexcept {
    if (!(maximum > minimum)) {
        return 0.0;
    }
    return 2.0 * (value - minimum) / (maximum - minimum) - 1.0;
}

double quantiseUnit(double value) noexcept {
    constexpr double kQuantum = 0x1p-32;
    return std::nearbyint(value / kQuantum) * kQuantum;
}

double quantiseDegrees(double degrees) noexcept {
    constexpr double kQuantum = 0x1p-28;
    return std::nearbyint(degrees / kQuantum) * kQuantum;
}

void staticMemberships(double u, double w, const MembershipOptions& options,
                       double out[kStaticFunctions]) noexcept {
    out[0] = options.left(u);
    out[1] = options.centre(u);
    out[2] = options.right(u);
    out[3] = options.bottom(w);
    out[4] = options.middle(w);
    out[5] = options.top(w);
}

void movementMemberships(double dx, double dy, double distance, bool moves,
                         const MembershipOptions& options,
                         double out[kMovementFunctions]) noexcept {
    if (!moves) {
        for (int k = 0; k < kMovementFunctions; ++k) {
            out[k] = 0.0;
        }
        return;
    }
    constexpr double kDegreesPerRadian = 57.295779513082320876798154814105;
    const double degrees = quantiseDegrees(std::atan2(dy, dx) * kDegreesPerRadian);
    for (int k = 0; k < kDirectionFunctions; ++k) {
        out[k] =
            directionMembership(degrees, kDirectionCentres[static_cast<std::size_t>(k)], options);
    }
    out[kDirectionFunctions + 0] = options.subtle(distance);
    out[kDirectionFunctions + 1] = options.moderate(distance);
    out[kDirectionFunctions + 2] = options.extreme(distance);
}

}  // namespace fm::fec
