#pragma once
// The serial-servo driver plugin: Pololu Maestro controllers over QtSerialPort.

#include <QObject>

#include "facemap/plugin/robot_driver_plugin.hpp"

namespace fm {

class SerialServoPlugin final : public QObject, public RobotDriverPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID FACEMAP_ROBOT_DRIVER_PLUGIN_IID FILE "info.json")
    Q_INTERFACES(fm::RobotDriverPlugin)

  public:
    [[nodiscard]] std::vector<DriverSetting> settings() const override;
    [[nodiscard]] std::unique_ptr<robot::RobotDriver> create(
        const nlohmann::json& config) const override;
};

}  // namespace fm
