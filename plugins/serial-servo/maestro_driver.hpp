#pragma once
// A robot driver for servos on a Pololu Maestro controller, over a serial port (QtSerialPort),
// speaking the compact protocol of facemap/robot/maestro_protocol.hpp. Actuator units are
// pulse widths in microseconds. A servo controller measures no markers: on its own this driver
// plays mapped expressions but cannot record a face. With a `tracker` setting it is paired
// with an external marker tracker (tracker_link.hpp) and records through it.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "facemap/robot/robot_driver.hpp"
#include "tracker_link.hpp"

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
    std::optional<TrackerLinkConfig> tracker;  // the markers' tracker, if the face has one
};

// {"port": "/dev/ttyACM0", "baud": 115200, "timeout_ms": 200, "device_speed_limit": true,
//  "channels": [{"channel": 0, "name": "jaw_open", "min_us": 1200, "max_us": 1800,
//                "neutral_us": 1500, "max_speed_us_per_s": 400}],
//  "tracker": "tcp://127.0.0.1:5555"}  (optional; see trackerLinkFromJson)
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
    [[nodiscard]] bool canMeasure() const override { return tracker_ != nullptr; }
    // The tracker's newest frame; throws fm::Error without a tracker.
    [[nodiscard]] Positions measureMarkers() override;
    // No nominal layout: the markers are wherever the tracker sees them.
    [[nodiscard]] Mesh markerMesh() const override { return {}; }
    [[nodiscard]] MarkerTracker* markerTracker() override { return tracker_.get(); }

  private:
    void write(const std::uint8_t* bytes, std::size_t size, const std::string& what);
    std::vector<std::uint8_t> read(std::size_t size, const std::string& what);
    void requireOpen(const std::string& what) const;

    MaestroConfig config_;
    SteadyClock clock_;
    std::unique_ptr<QSerialPort> port_;
    std::unique_ptr<StreamMarkerTracker> tracker_;
};

}  // namespace fm::robot
