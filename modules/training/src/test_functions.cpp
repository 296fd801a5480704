#include "facemap/training/test_functions.hpp"

#include <cmath>
#include <numbers>

namespace fm::training {

std::vector<Interval> ThesisTestFunction::bounds() const {
    return {{-halfWidth_, halfWidth_}, {-halfWidth_, halfWidth_}};
}

double ThesisTestFunction::value(double x, double y) {
    constexpr double pi = std::numbers::pi;
    return 2.0 * x * x + 2.0 * y * y - std::cos(2.0 * pi * x) - std::cos(4.0 * pi * x) -
           std::cos(3.0 * pi * y);
}

double ThesisTestFunction::evaluate(std::span<const double> position,
                                    ObjectiveWorkspace& /*workspace*/) const {
    return value(position[0], position[1]);
}

}  // namespace fm::training
