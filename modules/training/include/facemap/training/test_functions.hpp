#pragma once
// Objectives with known minima, to check the optimiser apart from the mapping engine.

#include "facemap/training/objective.hpp"

namespace fm::training {

// Thesis eq. (16): z = 2x^2 + 2y^2 - cos(2 pi x) - cos(4 pi x) - cos(3 pi y); many local
// minima from the cosines, the global minimum -3 at the origin. Bounds [-h, h] on both axes.
class ThesisTestFunction final : public Objective {
  public:
    explicit ThesisTestFunction(double halfWidth = 1.0) : halfWidth_(halfWidth) {}
    [[nodiscard]] int dimensions() const override { return 2; }
    [[nodiscard]] std::vector<Interval> bounds() const override;
    [[nodiscard]] double evaluate(std::span<const double> position,
                                  ObjectiveWorkspace& workspace) const override;
    [[nodiscard]] static double value(double x, double y);

  private:
    double halfWidth_;
};

}  // namespace fm::training
