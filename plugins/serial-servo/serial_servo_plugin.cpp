#include "serial_servo_plugin.hpp"

#include "maestro_driver.hpp"

namespace fm {

std::vector<DriverSetting> SerialServoPlugin::settings() const {
    return {{"port", "/dev/ttyACM0", "the Maestro's command port"},
            {"baud", 115200, "baud rate (the Maestro detects it)"},
            {"timeout_ms", 200, "milliseconds to wait for an answer"},
            {"device_speed_limit", true, "also set the Maestro's own speed limit"},
            {"channels", nlohmann::json::array(),
             "[{channel, name, min_us, max_us, neutral_us, max_speed_us_per_s}]"},
            {"tracker", "",
             "address of the marker tracker's stream (tcp://HOST:PORT, serial:/dev/DEVICE or "
             "pipe:/PATH); "
             "empty: no tracker, play only"}};
}

std::unique_ptr<robot::RobotDriver> SerialServoPlugin::create(const nlohmann::json& config) const {
    return std::make_unique<robot::MaestroDriver>(robot::maestroConfigFromJson(config));
}

}  // namespace fm
