#pragma once
// The safety layer between every caller and a driver:
// - each target is clamped to its actuator's [minimum, maximum];
// - each target moves away from the previous one by at most maxSpeed * (time since it was
//   sent), so the commanded trajectory never exceeds the maximum speed;
// - a driver that stops answering (DriverTimeout) gives a clear fm::Error, and once it answers
//   again the face is first taken back to neutral, at speed, before anything else.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "facemap/core/mesh.hpp"
#include "facemap/core/progress.hpp"
#include "facemap/robot/robot_driver.hpp"

namespace fm::robot {

struct SafetyOptions {
    double tick = 0.02;             // seconds between targets while moving
    double settleTimeout = 10.0;    // seconds to wait for the device to stop
    double settleTolerance = 1e-3;  // fraction of an actuator's range
    double settleTime = 0.1;        // seconds the positions must stay still
};

struct RobotStatus {
    bool connected = false;
    bool answering = true;
    bool moving = false;
    std::vector<std::string> errors;  // device errors and time-outs seen since the last status
    std::string text;
    std::string tracker;  // the paired marker tracker's status, empty without one
};

class SafeRobot {
  public:
    explicit SafeRobot(RobotDriver& driver, SafetyOptions options = {});

    [[nodiscard]] const std::vector<Actuator>& actuators() const { return actuators_; }
    [[nodiscard]] RobotDriver& driver() { return *driver_; }
    [[nodiscard]] Clock& clock() { return driver_->clock(); }
    [[nodiscard]] Eigen::VectorXd neutral() const;
    [[nodiscard]] Eigen::VectorXd clamp(const Eigen::VectorXd& pose) const;

    // Connects and takes the reported positions (clamped) as where targets start from.
    void connect();
    void disconnect();

    // One step towards `pose`: clamped, then limited by the time since the last target.
    // Returns the target that was sent.
    Eigen::VectorXd command(const Eigen::VectorXd& pose);
    // Commands every tick until the clamped pose is reached, then waits until settled.
    void moveTo(const Eigen::VectorXd& pose, const ProgressCallback& progress = {});
    // Waits until the device says it is still and its positions stay put for settleTime.
    void waitUntilSettled();
    [[nodiscard]] Eigen::VectorXd positions();
    [[nodiscard]] Positions measure();
    [[nodiscard]] RobotStatus status();

    [[nodiscard]] const Eigen::VectorXd& lastTarget() const { return lastTarget_; }
    [[nodiscard]] double lastTargetTime() const { return lastTime_; }
    // Called with every target sent (tests and logs).
    std::function<void(double time, const Eigen::VectorXd& target)> onTarget;
    // Called with messages worth showing a user (recovery to neutral).
    std::function<void(const std::string&)> log;

  private:
    template <typename Call>
    auto guarded(const std::string& what, Call call);
    void send(const Eigen::VectorXd& target);
    void recoverIfNeeded();
    void requireConnected(const std::string& what) const;
    void checkPose(const Eigen::VectorXd& pose) const;

    RobotDriver* driver_;
    SafetyOptions options_;
    std::vector<Actuator> actuators_;
    Eigen::VectorXd lastTarget_;
    double lastTime_ = 0.0;
    bool connected_ = false;
    bool lostContact_ = false;
    std::vector<std::string> pendingErrors_;
};

}  // namespace fm::robot
