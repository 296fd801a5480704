#include "facemap/robot/measured_deformer.hpp"

#include <algorithm>

namespace fm::robot {

MeasuredActuatorDeformer::MeasuredActuatorDeformer(int parameter, double neutralValue,
                                                   std::vector<Sample> samples)
    : parameter_(parameter), samples_(std::move(samples)) {
    const Eigen::Index rows = samples_.empty() ? 0 : samples_.front().displacement.rows();
    samples_.push_back({neutralValue, Positions::Zero(rows, 3)});
    std::sort(samples_.begin(), samples_.end(),
              [](const Sample& a, const Sample& b) { return a.value < b.value; });
}

void MeasuredActuatorDeformer::accumulate(const Positions& /*neutral*/,
                                          const Eigen::VectorXd& values,
                                          Positions& displacement) const {
    const double v = values[parameter_];
    if (v <= samples_.front().value) {
        displacement += samples_.front().displacement;
        return;
    }
    if (v >= samples_.back().value) {
        displacement += samples_.back().displacement;
        return;
    }
    for (std::size_t i = 1; i < samples_.size(); ++i) {
        if (v <= samples_[i].value) {
            const Sample& a = samples_[i - 1];
            const Sample& b = samples_[i];
            const double t = (v - a.value) / (b.value - a.value);
            displacement += (1.0 - t) * a.displacement + t * b.displacement;
            return;
        }
    }
}

}  // namespace fm::robot
