#include "facemap/robot/playback.hpp"

namespace fm::robot {

Eigen::VectorXd poseFromValues(const SafeRobot& robot,
                               const std::vector<std::pair<std::string, double>>& values,
                               const std::string& origin) {
    Eigen::VectorXd pose = robot.neutral();
    const std::vector<Actuator>& actuators = robot.actuators();
    for (const auto& [name, value] : values) {
        std::size_t i = 0;
        while (i < actuators.size() && actuators[i].name != name) {
            ++i;
        }
        if (i == actuators.size()) {
            std::string known;
            for (const Actuator& a : actuators) {
                known += (known.empty() ? "" : ", ") + a.name;
            }
            throw Error::inFile(origin, "'" + name + "' is not an actuator of this robot (" +
                                            known + "): was the table made for another face?");
        }
        pose[static_cast<Eigen::Index>(i)] = value;
    }
    return pose;
}

PlaybackStep playPose(SafeRobot& robot, const std::string& label,
                      const std::vector<std::pair<std::string, double>>& values,
                      double holdSeconds) {
    PlaybackStep step;
    step.label = label;
    step.requested = poseFromValues(robot, values, label);
    step.commanded = robot.clamp(step.requested);
    for (std::size_t i = 0; i < robot.actuators().size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        if (step.commanded[k] != step.requested[k]) {
            step.clamped.push_back(robot.actuators()[i].name);
        }
    }
    robot.moveTo(step.requested);
    robot.clock().sleepFor(holdSeconds);
    step.reached = robot.positions();
    return step;
}

}  // namespace fm::robot
