#pragma once
// The robot-driver plugin interface. A robot-driver plugin is a Qt plugin whose info.json has
// "kind": "robot-driver" (plus the fields every plugin has: id, name, description, authors,
// version, apiVersion) and optionally "regions": the robot's region labels, relative to the
// resources folder. It makes drivers (fm::robot::RobotDriver, no Qt) from a JSON config; the
// safety layer (fm::robot::SafeRobot) and recording sit on top, the same for every driver.

#include <QtPlugin>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facemap/robot/robot_driver.hpp"

namespace fm {

struct DriverSetting {
    std::string key;
    nlohmann::json defaultValue;
    std::string help;
};

class RobotDriverPlugin {
  public:
    virtual ~RobotDriverPlugin() = default;
    // The keys `create` reads, with their defaults, for tools and the studio to show.
    [[nodiscard]] virtual std::vector<DriverSetting> settings() const = 0;
    // A driver, not yet connected. Throws fm::Error naming the bad config field.
    [[nodiscard]] virtual std::unique_ptr<robot::RobotDriver> create(
        const nlohmann::json& config) const = 0;
};

}  // namespace fm

#define FACEMAP_ROBOT_DRIVER_PLUGIN_IID "org.facemap.RobotDriverPlugin/1"
Q_DECLARE_INTERFACE(fm::RobotDriverPlugin, FACEMAP_ROBOT_DRIVER_PLUGIN_IID)
