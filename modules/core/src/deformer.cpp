#include "facemap/core/deformer.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fm {

LinearShapeDeformer::LinearShapeDeformer(int parameter, std::vector<VertexOffset> offsets)
    : parameter_(parameter), offsets_(std::move(offsets)) {}

void LinearShapeDeformer::accumulate(const Positions& /*neutral*/, const Eigen::VectorXd& values,
                                     Positions& displacement) const {
    const double value = values[parameter_];
    if (value == 0.0) {
        return;
    }
    for (const VertexOffset& entry : offsets_) {
        displacement.row(entry.vertex) += value * entry.offset.transpose();
    }
}

JawRotationDeformer::JawRotationDeformer(int parameter, Eigen::Vector3d pivot,
                                         Eigen::Vector3d axis, double maxAngleRadians,
                                         std::vector<double> weights)
    : parameter_(parameter),
      pivot_(std::move(pivot)),
      axis_(axis.normalized()),
      maxAngle_(maxAngleRadians),
      weights_(std::move(weights)) {}

void JawRotationDeformer::accumulate(const Positions& neutral, const Eigen::VectorXd& values,
                                     Positions& displacement) const {
    const double value = values[parameter_];
    if (value == 0.0) {
        return;
    }
    const auto count = std::min<Eigen::Index>(neutral.rows(), std::ssize(weights_));
    for (Eigen::Index i = 0; i < count; ++i) {
        const double weight = weights_[static_cast<std::size_t>(i)];
        if (weight == 0.0) {
            continue;
        }
        const Eigen::AngleAxisd rotation(weight * value * maxAngle_, axis_);
        const Eigen::Vector3d point = neutral.row(i).transpose();
        const Eigen::Vector3d moved = pivot_ + rotation * (point - pivot_);
        displacement.row(i) += (moved - point).transpose();
    }
}

}  // namespace fm
