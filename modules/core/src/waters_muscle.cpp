#include <cmath>
#include <numbers>

#include "facemap/core/deformer.hpp"

namespace fm {

WatersMuscleDeformer::WatersMuscleDeformer(int parameter, WatersMuscleShape shape,
                                           WatersVariant variant)
    : parameter_(parameter), shape_(std::move(shape)), variant_(variant) {}

void WatersMuscleDeformer::accumulate(const Positions& neutral, const Eigen::VectorXd& values,
                                      Positions& displacement) const {
    const double value = values[parameter_];
    if (value == 0.0) {
        return;
    }
    for (Eigen::Index i = 0; i < neutral.rows(); ++i) {
        displacement.row(i) += displacementOf(neutral.row(i).transpose(), value).transpose();
    }
}

Eigen::Vector3d WatersMuscleDeformer::displacementOf(const Eigen::Vector3d& point,
                                                     double value) const {
    // Published 1987 form. The SimpleFace variant is filled in with the Waters plugin.
    const Eigen::Vector3d axis = shape_.insertion - shape_.attachment;
    const Eigen::Vector3d fromAttachment = point - shape_.attachment;
    const double distance = fromAttachment.norm();
    const double axisLength = axis.norm();
    if (distance == 0.0 || axisLength == 0.0 || distance > shape_.fallEnd) {
        return Eigen::Vector3d::Zero();
    }
    const double cosine = fromAttachment.dot(axis) / (distance * axisLength);
    const double zoneCosine = std::cos(shape_.zoneAngleDegrees * std::numbers::pi / 180.0);
    if (cosine < zoneCosine) {
        return Eigen::Vector3d::Zero();
    }
    double radial = 0.0;
    if (distance < shape_.fallStart) {
        radial = std::cos((1.0 - distance / shape_.fallStart) * std::numbers::pi / 2.0);
    } else {
        radial = std::cos((distance - shape_.fallStart) / (shape_.fallEnd - shape_.fallStart) *
                          std::numbers::pi / 2.0);
    }
    return -value * cosine * radial * fromAttachment / distance;
}

}  // namespace fm
