#include <algorithm>
#include <cmath>
#include <numbers>

#include "facemap/core/deformer.hpp"

namespace fm {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

// Where a point sits relative to the muscle; `inside` is false outside the zone.
struct ZonePosition {
    bool inside = false;
    double distance = 0.0;                                        // D = |P - A|
    double angle = 0.0;                                           // theta, radians
    Eigen::Vector3d towardsAttachment = Eigen::Vector3d::Zero();  // (A - P) / D
};

ZonePosition locate(const WatersMuscleShape& shape, const Eigen::Vector3d& point) {
    ZonePosition where;
    const Eigen::Vector3d axis = shape.insertion - shape.attachment;
    const Eigen::Vector3d fromAttachment = point - shape.attachment;
    const double axisLength = axis.norm();
    where.distance = fromAttachment.norm();
    // The attachment itself is bone and does not move; a zero-length muscle has no axis.
    if (where.distance == 0.0 || axisLength == 0.0 || where.distance >= shape.fallEnd) {
        return where;
    }
    const double cosine =
        std::clamp(fromAttachment.dot(axis) / (where.distance * axisLength), -1.0, 1.0);
    where.angle = std::acos(cosine);
    const double zoneAngle = shape.zoneAngleDegrees * std::numbers::pi / 180.0;
    if (where.angle > zoneAngle) {
        return where;
    }
    where.inside = true;
    where.towardsAttachment = -fromAttachment / where.distance;
    return where;
}

double published1987Magnitude(const WatersMuscleShape& shape, const ZonePosition& where) {
    const double distance = where.distance;
    double radial = 0.0;
    if (distance < shape.fallStart) {
        radial = std::cos((1.0 - distance / shape.fallStart) * kHalfPi);
    } else {
        radial =
            std::cos((distance - shape.fallStart) / (shape.fallEnd - shape.fallStart) * kHalfPi);
    }
    return std::cos(where.angle) * radial;
}

double simpleFaceMagnitude(const WatersMuscleShape& shape, const ZonePosition& where) {
    const double zoneAngle = shape.zoneAngleDegrees * std::numbers::pi / 180.0;
    const double angular = zoneAngle > 0.0 ? std::cos(where.angle / zoneAngle * kHalfPi) : 0.0;

    const double length = (shape.insertion - shape.attachment).norm();
    const double distance = where.distance;
    const double plateauEnd = length < shape.fallEnd ? length : shape.fallStart;
    const double release = std::min(shape.fallStart, plateauEnd);
    double pull = 0.0;
    if (distance < release) {
        pull = distance * std::sin(distance / release * kHalfPi);
    } else if (distance <= plateauEnd) {
        pull = distance;
    } else {
        pull =
            plateauEnd * std::cos((distance - plateauEnd) / (shape.fallEnd - plateauEnd) * kHalfPi);
    }
    return WatersMuscleDeformer::kSimpleFaceShortening * angular * pull;
}

}  // namespace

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
    const ZonePosition where = locate(shape_, point);
    if (!where.inside) {
        return Eigen::Vector3d::Zero();
    }
    const double magnitude = variant_ == WatersVariant::SimpleFace
                                 ? simpleFaceMagnitude(shape_, where)
                                 : published1987Magnitude(shape_, where);
    return value * magnitude * where.towardsAttachment;
}

}  // namespace fm
