#pragma once
// The 17 fuzzy membership functions of a vertex (ALGORITHM.md §2, thesis 3.6): 6 on its
// normalised neutral position, 8 on the direction of a movement and 3 on its normalised
// distance. Every breakpoint is an option; the defaults are the spec's.

#include <array>
#include <limits>
#include <string>
#include <string_view>

namespace fm::fec {

inline constexpr int kStaticFunctions = 6;
inline constexpr int kDirectionFunctions = 8;
inline constexpr int kDistanceFunctions = 3;
inline constexpr int kMovementFunctions = kDirectionFunctions + kDistanceFunctions;  // 11
inline constexpr int kMembershipFunctions = kStaticFunctions + kMovementFunctions;   // 17

// Column names in the order of ALGORITHM.md §2 (the movement "left"/"right" are prefixed to
// tell them from the static ones).
inline constexpr std::array<std::string_view, kMembershipFunctions> kMembershipNames{
    "left",      "centre",     "right",     "bottom",     "middle",  "top",
    "up",        "down",       "move-left", "move-right", "up-left", "up-right",
    "down-left", "down-right", "subtle",    "moderate",   "extreme"};

// Centre direction in degrees of each direction function (columns 6..13).
inline constexpr std::array<double, kDirectionFunctions> kDirectionCentres{
    90.0, -90.0, 180.0, 0.0, 135.0, 45.0, -135.0, -45.0};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// trap(x; a, b, c, d): 0 for x <= a, linear up to 1 at b, 1 on [b, c], linear down to 0 at
// d, 0 from d on. a = b = -inf or c = d = +inf make a shoulder. Where a == b (or c == d)
// are finite the step belongs to the plateau: trap(b) = 1.
struct Trapezoid {
    double a = 0.0;
    double b = 0.0;
    double c = 0.0;
    double d = 0.0;

    [[nodiscard]] double operator()(double x) const noexcept;
    // Throws fm::Error (field `name`) unless a <= b <= c <= d and none is NaN.
    void validate(const std::string& name) const;
};

struct MembershipOptions {
    // Static position on u (x) and w (y), both normalised to [-1, 1].
    Trapezoid left{-kInfinity, -kInfinity, -0.5, 0.0};
    Trapezoid centre{-0.75, -0.25, 0.25, 0.75};
    Trapezoid right{0.0, 0.5, kInfinity, kInfinity};
    Trapezoid bottom{-kInfinity, -kInfinity, -0.5, 0.0};
    Trapezoid middle{-0.75, -0.25, 0.25, 0.75};
    Trapezoid top{0.0, 0.5, kInfinity, kInfinity};
    // Direction: 1 within `directionFull` degrees of the centre direction, falling linearly
    // to 0 at `directionZero` degrees.
    double directionFull = 15.0;
    double directionZero = 60.0;
    // Distance, on the normalised distance n in [0, 1].
    Trapezoid subtle{-kInfinity, -kInfinity, 0.2, 0.4};
    Trapezoid moderate{0.2, 0.4, 0.6, 0.8};
    Trapezoid extreme{0.6, 0.8, kInfinity, kInfinity};

    void validate() const;  // throws fm::Error naming the bad option
};

// Wrapped angular distance between two directions in degrees, in [0, 180].
[[nodiscard]] double angularDistance(double degreesA, double degreesB) noexcept;

// Membership of direction `degrees` in the function centred on `centreDegrees`.
[[nodiscard]] double directionMembership(double degrees, double centreDegrees,
                                         const MembershipOptions& options) noexcept;

// Maps `value` from [minimum, maximum] to [-1, 1]; 0 when the range is empty.
[[nodiscard]] double normaliseToUnitRange(double value, double minimum, double maximum) noexcept;

// Inputs of the membership functions are rounded to a power-of-two grid (2^-32 for the
// normalised position and distance, 2^-28 degree for the direction): far below any difference
// that means something, and enough to absorb the rounding noise (1e-16 relative) of a change
// of units or a shift of the face, which would otherwise flip exact ties between symmetric
// vertices and make the result depend on the units after all.
[[nodiscard]] double quantiseUnit(double value) noexcept;
[[nodiscard]] double quantiseDegrees(double degrees) noexcept;

// The 6 static memberships (columns 0..5) of normalised position (u, w).
void staticMemberships(double u, double w, const MembershipOptions& options,
                       double out[kStaticFunctions]) noexcept;

// The 11 movement memberships (columns 6..16) of displacement (dx, dy) whose normalised
// distance is `distance` (the direction is quantised here; quantise `distance` first). A
// displacement that does not move (`moves` false: its 2D magnitude is within the noise threshold)
// has all 11 at 0: no movement is not a subtle movement.
void movementMemberships(double dx, double dy, double distance, bool moves,
                         const MembershipOptions& options, double out[kMovementFunctions]) noexcept;

}  // namespace fm::fec
