#include "facemap/robot/safe_robot.hpp"

#include <algorithm>
#include <cmath>

namespace fm::robot {

SafeRobot::SafeRobot(RobotDriver& driver, SafetyOptions options)
    : driver_(&driver), options_(options), actuators_(driver.actuators()) {
    if (actuators_.empty()) {
        throw Error("robot '" + driver.name() + "' has no actuators");
    }
    for (const Actuator& a : actuators_) {
        if (!(std::isfinite(a.minimum) && std::isfinite(a.maximum) && a.minimum <= a.maximum &&
              a.neutral >= a.minimum && a.neutral <= a.maximum && std::isfinite(a.maxSpeed) &&
              a.maxSpeed > 0.0)) {
            throw Error("robot '" + driver.name() + "': actuator '" + a.name +
                        "' needs minimum <= neutral <= maximum and a positive maximum speed");
        }
    }
    if (!(options_.tick > 0.0)) {
        throw Error("robot safety: the tick must be positive");
    }
    lastTarget_ = neutral();
}

Eigen::VectorXd SafeRobot::neutral() const {
    Eigen::VectorXd pose(static_cast<Eigen::Index>(actuators_.size()));
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        pose[static_cast<Eigen::Index>(i)] = actuators_[i].neutral;
    }
    return pose;
}

void SafeRobot::checkPose(const Eigen::VectorXd& pose) const {
    if (pose.size() != static_cast<Eigen::Index>(actuators_.size())) {
        throw Error("robot '" + driver_->name() + "': a pose needs " +
                    std::to_string(actuators_.size()) + " values, got " +
                    std::to_string(pose.size()));
    }
}

Eigen::VectorXd SafeRobot::clamp(const Eigen::VectorXd& pose) const {
    checkPose(pose);
    Eigen::VectorXd clamped = pose;
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        // A NaN target goes to neutral rather than anywhere the device might read it as.
        clamped[k] = std::isfinite(pose[k])
                         ? std::clamp(pose[k], actuators_[i].minimum, actuators_[i].maximum)
                         : actuators_[i].neutral;
    }
    return clamped;
}

template <typename Call>
auto SafeRobot::guarded(const std::string& what, Call call) {
    try {
        return call();
    } catch (const DriverTimeout& timeout) {
        lostContact_ = true;
        const std::string message = "robot '" + driver_->name() + "' did not answer (" + what +
                                    "): " + timeout.message() +
                                    "; it goes back to neutral once it answers again";
        pendingErrors_.push_back(message);
        throw Error(message);
    }
}

void SafeRobot::requireConnected(const std::string& what) const {
    if (!connected_) {
        throw Error("robot '" + driver_->name() + "' is not connected (" + what + ")");
    }
}

void SafeRobot::send(const Eigen::VectorXd& target) {
    guarded("set targets", [&] {
        driver_->sendTargets(target);
        return 0;
    });
    lastTarget_ = target;
    lastTime_ = driver_->clock().now();
    if (onTarget) {
        onTarget(lastTime_, lastTarget_);
    }
}

void SafeRobot::connect() {
    if (connected_) {
        return;
    }
    driver_->connect();
    connected_ = true;
    lostContact_ = false;
    lastTarget_ = clamp(guarded("read positions", [&] { return driver_->readPositions(); }));
    lastTime_ = driver_->clock().now();
}

void SafeRobot::disconnect() {
    if (connected_) {
        driver_->disconnect();
    }
    connected_ = false;
}

void SafeRobot::recoverIfNeeded() {
    if (!lostContact_) {
        return;
    }
    // Any answer means it is back; start from where it says it is, then go to neutral.
    const Eigen::VectorXd reported =
        guarded("check that it answers", [&] { return driver_->readPositions(); });
    lostContact_ = false;
    lastTarget_ = clamp(reported);
    lastTime_ = driver_->clock().now();
    if (log) {
        log("robot '" + driver_->name() + "' answers again: returning to neutral");
    }
    moveTo(neutral());
}

Eigen::VectorXd SafeRobot::command(const Eigen::VectorXd& pose) {
    requireConnected("command");
    recoverIfNeeded();
    const Eigen::VectorXd wanted = clamp(pose);
    const double elapsed = std::max(0.0, driver_->clock().now() - lastTime_);
    Eigen::VectorXd target = lastTarget_;
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        const double step = actuators_[i].maxSpeed * elapsed;
        target[k] = std::clamp(wanted[k], lastTarget_[k] - step, lastTarget_[k] + step);
        // Rounding can push a limited step a hair past the limits: clamp again.
        target[k] = std::clamp(target[k], actuators_[i].minimum, actuators_[i].maximum);
    }
    send(target);
    return target;
}

void SafeRobot::moveTo(const Eigen::VectorXd& pose, const ProgressCallback& progress) {
    requireConnected("move");
    recoverIfNeeded();
    const Eigen::VectorXd wanted = clamp(pose);
    const Eigen::VectorXd start = lastTarget_;
    double longest = 0.0;  // seconds the slowest actuator needs
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        longest = std::max(longest, std::abs(wanted[k] - start[k]) / actuators_[i].maxSpeed);
    }
    const int ticks = static_cast<int>(std::ceil(longest / options_.tick)) + 1;
    for (int t = 0; t < ticks + 1000 && lastTarget_ != wanted; ++t) {
        driver_->clock().sleepFor(options_.tick);
        command(wanted);
        if (!reportProgress(progress, std::min(1.0, (t + 1.0) / ticks), "moving")) {
            throw Cancelled{};
        }
    }
    waitUntilSettled();
}

void SafeRobot::waitUntilSettled() {
    requireConnected("wait until settled");
    Clock& clock = driver_->clock();
    const double start = clock.now();
    Eigen::VectorXd tolerance(static_cast<Eigen::Index>(actuators_.size()));
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        tolerance[static_cast<Eigen::Index>(i)] = std::max(
            1e-12, options_.settleTolerance * (actuators_[i].maximum - actuators_[i].minimum));
    }
    Eigen::VectorXd previous = guarded("read positions", [&] { return driver_->readPositions(); });
    double stillSince = clock.now();
    while (true) {
        clock.sleepFor(options_.tick);
        const bool moving = guarded("moving state", [&] { return driver_->moving(); });
        const Eigen::VectorXd now =
            guarded("read positions", [&] { return driver_->readPositions(); });
        const bool still =
            !moving && ((now - previous).cwiseAbs().array() <= tolerance.array()).all();
        if (!still) {
            stillSince = clock.now();
        } else if (clock.now() - stillSince >= options_.settleTime) {
            return;
        }
        previous = now;
        if (clock.now() - start > options_.settleTimeout) {
            throw Error("robot '" + driver_->name() + "' did not settle within " +
                        std::to_string(options_.settleTimeout) + " s");
        }
    }
}

Eigen::VectorXd SafeRobot::positions() {
    requireConnected("read positions");
    recoverIfNeeded();
    return guarded("read positions", [&] { return driver_->readPositions(); });
}

Positions SafeRobot::measure() {
    requireConnected("measure");
    recoverIfNeeded();
    if (!driver_->canMeasure()) {
        throw Error("robot '" + driver_->name() +
                    "' cannot measure its markers: its driver has no tracker");
    }
    return guarded("measure markers", [&] { return driver_->measureMarkers(); });
}

RobotStatus SafeRobot::status() {
    RobotStatus status;
    status.connected = connected_;
    status.errors = std::move(pendingErrors_);
    pendingErrors_.clear();
    if (connected_) {
        try {
            recoverIfNeeded();
            status.moving = guarded("moving state", [&] { return driver_->moving(); });
            for (std::string& error :
                 guarded("read errors", [&] { return driver_->readErrors(); })) {
                status.errors.push_back(std::move(error));
            }
        } catch (const Error& error) {
            status.errors.push_back(error.message());
        }
    }
    if (const MarkerTracker* tracker = driver_->markerTracker()) {
        status.tracker = tracker->status();
    }
    status.answering = !lostContact_;
    status.text = !connected_     ? "disconnected"
                  : lostContact_  ? "not answering"
                  : status.moving ? "moving"
                                  : "ready";
    return status;
}

}  // namespace fm::robot
