#pragma once
// What a robot face's driver offers (thesis 2.2.6, 5.1): actuators with hard limits and a
// maximum speed, connect/disconnect, targets, the positions the device reports, and marker
// measurements (its own, or an external MarkerTracker's). Drivers send what they are given;
// limits and speed are enforced one layer up, in SafeRobot, so that every driver gets them.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facemap/core/error.hpp"
#include "facemap/core/mesh.hpp"
#include "facemap/robot/clock.hpp"
#include "facemap/robot/marker_tracker.hpp"

namespace fm::robot {

struct Actuator {
    std::string name;
    double minimum = 0.0;
    double maximum = 1.0;
    double maxSpeed = 1.0;  // units per second, > 0
    double neutral = 0.0;
    std::string unit;  // "mm", "deg", "us"
};

// Thrown by a driver when the device does not answer within its time-out.
class DriverTimeout : public Error {
  public:
    using Error::Error;
};

class RobotDriver {
  public:
    virtual ~RobotDriver() = default;
    [[nodiscard]] virtual std::string name() const = 0;
    [[nodiscard]] virtual std::vector<Actuator> actuators() const = 0;
    // The time the device lives in (steady for hardware, simulated for a simulator).
    [[nodiscard]] virtual Clock& clock() = 0;

    virtual void connect() = 0;  // throws fm::Error with the reason
    virtual void disconnect() = 0;
    [[nodiscard]] virtual bool connected() const = 0;

    // One target per actuator, sent as given.
    virtual void sendTargets(const Eigen::VectorXd& targets) = 0;
    // The actuator positions the device reports.
    [[nodiscard]] virtual Eigen::VectorXd readPositions() = 0;
    [[nodiscard]] virtual bool moving() = 0;
    // Device error flags as text (and cleared on the device); empty when all is well.
    [[nodiscard]] virtual std::vector<std::string> readErrors() = 0;

    // Marker (vertex) positions, one row per vertex of markerMesh(). A driver with no
    // tracker says so in canMeasure() and throws fm::Error here.
    [[nodiscard]] virtual bool canMeasure() const = 0;
    [[nodiscard]] virtual Positions measureMarkers() = 0;
    // The markers' nominal layout and triangles, for display; recording uses measurements.
    [[nodiscard]] virtual Mesh markerMesh() const = 0;

    // The external tracker this driver is paired with, or none. With one, recording
    // measures through it (and waits for its markers to stop moving) instead of calling
    // measureMarkers(); the driver keeps owning it.
    [[nodiscard]] virtual MarkerTracker* markerTracker() { return nullptr; }
};

}  // namespace fm::robot
