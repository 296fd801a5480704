#pragma once
// Playing mapped expressions on a robot: a lookup-table entry names actuator values; the pose
// holds them (others neutral) and goes through the safety layer, so a table made for other
// limits is clamped, never obeyed past them.

#include <string>
#include <utility>
#include <vector>

#include "facemap/robot/safe_robot.hpp"

namespace fm::robot {

struct PlaybackStep {
    std::string label;
    Eigen::VectorXd requested;         // the table's values, others neutral
    Eigen::VectorXd commanded;         // after clamping to the limits
    Eigen::VectorXd reached;           // the positions the robot reported once settled
    std::vector<std::string> clamped;  // actuators whose value was outside their limits
};

// Throws fm::Error naming a value whose actuator the robot does not have.
[[nodiscard]] Eigen::VectorXd poseFromValues(
    const SafeRobot& robot, const std::vector<std::pair<std::string, double>>& values,
    const std::string& origin);

// Moves to the pose, waits until settled, holds it for `holdSeconds`.
[[nodiscard]] PlaybackStep playPose(SafeRobot& robot, const std::string& label,
                                    const std::vector<std::pair<std::string, double>>& values,
                                    double holdSeconds);

}  // namespace fm::robot
