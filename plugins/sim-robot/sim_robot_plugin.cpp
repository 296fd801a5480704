#include "sim_robot_plugin.hpp"

#include "sim_robot.hpp"

namespace fm {

std::vector<DriverSetting> SimRobotPlugin::settings() const {
    const robot::SimRobotConfig defaults;
    return {{"limits", nlohmann::json::object(),
             "per actuator [min, max], e.g. {\"jaw_open\": [0, 15]}"},
            {"max_speed", nlohmann::json::object(), "per actuator, units per second"},
            {"servo_speed_factor", defaults.servoSpeedFactor,
             "the servos' speed relative to max_speed"},
            {"latency", defaults.latency, "seconds from a target to the servo moving"},
            {"noise", defaults.noise, "std of each measured marker coordinate, mm"},
            {"seed", defaults.seed, "seed of the measurement noise"},
            {"timeout", defaults.timeout, "seconds before a call times out"},
            {"real_time", defaults.realTime, "false: simulated time (instant)"},
            {"silent_from", defaults.silentFrom,
             "seconds of robot time after which it stops answering (with silent_for)"},
            {"silent_for", defaults.silentFor,
             "seconds it does not answer from silent_from (0: it always answers)"}};
}

std::unique_ptr<robot::RobotDriver> SimRobotPlugin::create(const nlohmann::json& config) const {
    return std::make_unique<robot::SimRobot>(robot::simRobotConfigFromJson(config));
}

}  // namespace fm
