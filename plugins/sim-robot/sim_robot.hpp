#pragma once
// A simulated robot face (no Qt): rigid parts on servos - eyebrow plates that rise and tilt,
// eyelids on a hinge, a jaw hinge, lip-corner levers - joined by a flexible lip skin, about
// three hundred markers. The servos follow their targets after a latency at a finite speed,
// and every measurement carries seeded Gaussian noise, so recording it meets the problems a
// real robot has. Units: millimetres and degrees, in the canonical frame (+Y up, +Z towards
// the viewer, +X towards the viewer's right = the subject's left).

#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "facemap/core/region.hpp"
#include "facemap/robot/robot_driver.hpp"

namespace fm::robot {

struct SimRobotConfig {
    std::map<std::string, std::pair<double, double>> limits;  // per actuator: min, max
    std::map<std::string, double> maxSpeed;                   // per actuator, units/s
    double servoSpeedFactor = 1.5;  // the servos' own speed, relative to maxSpeed
    double latency = 0.03;          // seconds from a target to the servo starting
    double noise = 0.05;            // std of each measured coordinate, mm
    unsigned seed = 1;
    double timeout = 0.5;   // seconds a call waits before a time-out when not answering
    bool realTime = false;  // false: simulated time, sleeps return at once
    // A robot that stops answering for a while (to try time-outs and recovery): from
    // silentFrom seconds after it was made, for silentFor seconds (0: it always answers).
    double silentFrom = 0.0;
    double silentFor = 0.0;
};

// Reads {"limits": {"jaw_open": [0, 15]}, "max_speed": {...}, "servo_speed_factor": 1.5,
// "latency": 0.03, "noise": 0.05, "seed": 1, "timeout": 0.5, "real_time": false,
// "silent_from": 0, "silent_for": 0}.
// Throws fm::Error naming the field.
[[nodiscard]] SimRobotConfig simRobotConfigFromJson(const nlohmann::json& config);

class SimRobot final : public RobotDriver {
  public:
    explicit SimRobot(SimRobotConfig config = {});

    [[nodiscard]] std::string name() const override { return "sim-robot"; }
    [[nodiscard]] std::vector<Actuator> actuators() const override { return actuators_; }
    [[nodiscard]] Clock& clock() override { return *clock_; }
    void connect() override;
    void disconnect() override;
    [[nodiscard]] bool connected() const override { return connected_; }
    void sendTargets(const Eigen::VectorXd& targets) override;
    [[nodiscard]] Eigen::VectorXd readPositions() override;
    [[nodiscard]] bool moving() override;
    [[nodiscard]] std::vector<std::string> readErrors() override;
    [[nodiscard]] bool canMeasure() const override { return true; }
    [[nodiscard]] Positions measureMarkers() override;
    [[nodiscard]] Mesh markerMesh() const override;

    // The ground truth, for tests only: marker positions for actuator values, noise-free.
    [[nodiscard]] Positions markersAt(const Eigen::VectorXd& values) const;
    [[nodiscard]] const Eigen::VectorXd& servoPositions() const { return actual_; }
    // Every target the driver was sent, with its time (tests check the safety layer).
    struct SentTarget {
        double time;
        Eigen::VectorXd target;
    };
    [[nodiscard]] const std::vector<SentTarget>& sentTargets() const { return sent_; }
    // A robot that stops answering: every call waits the time-out and throws DriverTimeout.
    void setAnswering(bool answering) { answering_ = answering; }
    // The regions of the face: lips, chin, eyelids, eyebrow plates.
    [[nodiscard]] RegionSet regions() const;

  private:
    void answerOrTimeOut(const char* what);
    void advance();
    Positions markersOf(const Eigen::VectorXd& values) const;

    SimRobotConfig config_;
    std::unique_ptr<Clock> clock_;
    std::vector<Actuator> actuators_;
    Mesh mesh_;
    std::vector<int> part_;  // per vertex
    std::vector<double> leverWeight_;
    Eigen::VectorXd actual_;
    Eigen::VectorXd active_;
    std::deque<SentTarget> pending_;
    std::vector<SentTarget> sent_;
    double time_ = 0.0;
    double createdAt_ = 0.0;  // silentFrom counts from here
    bool connected_ = false;
    bool answering_ = true;
    std::mt19937_64 random_;
    std::normal_distribution<double> gauss_{0.0, 1.0};
};

}  // namespace fm::robot
