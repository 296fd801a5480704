#pragma once
// A robot driver for servos on a Pololu Maestro controller, over a serial port (QtSerialPort),
// speaking the compact protocol of facemap/robot/maestro_protocol.hpp. Actuator units are
// pulse widths in microseconds. A servo controller measures no markers: canMeasure() is false,
// so this driver plays mapped expressions but cannot record a face on its own.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facemap/robot/robot_driver.hpp"

class QSerialPort;

namespace fm::robot {

struct MaestroChannel {
    int channel = 0;
    Actuator actuator;  // in microseconds
};

struct MaestroConfig {
    std::string port;  // "/dev/ttyACM0"
    int baud = 115200;
    int timeoutMs = 200;
    bool deviceSpeedLimit = true;  // also set the Maestro's own speed limit per channel
    std::vector<MaestroChannel> channels;
};

// {"port": "/dev/ttyACM0", "baud": 115200, "timeout_ms": 200, "device_speed_limit": true,
//  "channels": [{"channel": 0, "name": "jaw_open", "min_us": 1200, "max_us": 1800,
//                "neutral_us": 1500, "max_speed_us_per_s": 400}]}
// Throws fm::Error naming the field.
[[nodiscard]] MaestroConfig maestroConfigFromJson(const nlohmann::json& config);

class MaestroDriver final : public RobotDriver {
  public:
    explicit MaestroDriver(MaestroConfig config);
    ~MaestroDriver() override;

    [[nodiscard]] std::string name() const override { return "serial-servo"; }
    [[nodiscard]] std::vector<Actuator> actuators() const override;
    [[nodiscard]] Clock& clock() override { return clock_; }
    void connect() override;
    void disconnect() override;
    [[nodiscard]] bool connected() const override;
    void sendTargets(const Eigen::VectorXd& targets) override;
    [[nodiscard]] Eigen::VectorXd readPositions() override;
    [[nodiscard]] bool moving() override;
    [[nodiscard]] std::vector<std::string> readErrors() override;
    [[nodiscard]] bool canMeasure() const override { return false; }
    [[nodiscard]] Positions measureMarkers() override;
    [[nodiscard]] Mesh markerMesh() const override { return {}; }

  private:
    void write(const std::uint8_t* bytes, std::size_t size, const std::string& what);
    std::vector<std::uint8_t> read(std::size_t size, const std::string& what);
    void requireOpen(const std::string& what) const;

    MaestroConfig config_;
    SteadyClock clock_;
    std::unique_ptr<QSerialPort> port_;
};

}  // namespace fm::robot
