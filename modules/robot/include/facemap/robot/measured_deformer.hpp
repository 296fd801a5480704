#pragma once
// A display deformer for a recorded robot face: per actuator, the measured displacements at
// the recorded values, interpolated piecewise-linearly (0 at neutral). It lets the studio's
// sliders show a robot face; mapping uses the measured expressions themselves.

#include <vector>

#include "facemap/core/deformer.hpp"

namespace fm::robot {

class MeasuredActuatorDeformer final : public Deformer {
  public:
    struct Sample {
        double value = 0.0;
        Positions displacement;  // measured positions - measured neutral
    };
    MeasuredActuatorDeformer(int parameter, double neutralValue, std::vector<Sample> samples);
    [[nodiscard]] std::string kind() const override { return "measured-actuator"; }
    [[nodiscard]] std::vector<int> parameters() const override { return {parameter_}; }
    void accumulate(const Positions& neutral, const Eigen::VectorXd& values,
                    Positions& displacement) const override;

  private:
    int parameter_;
    std::vector<Sample> samples_;  // sorted by value, neutral included with zero displacement
};

}  // namespace fm::robot
