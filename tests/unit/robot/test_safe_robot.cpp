// The safety layer: every target within the limits and under the maximum speed, whatever the
// caller asks (a property test over random command streams); time-outs and the return to
// neutral once the robot answers again.

#include <gtest/gtest.h>

#include <random>

#include "facemap/robot/safe_robot.hpp"
#include "sim_robot.hpp"

namespace {

using fm::robot::SafeRobot;
using fm::robot::SimRobot;
using fm::robot::SimRobotConfig;

int actuatorIndex(const SimRobot& robot, const std::string& name) {
    const auto actuators = robot.actuators();
    for (std::size_t i = 0; i < actuators.size(); ++i) {
        if (actuators[i].name == name) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

// Checks the driver's log of targets: within limits, and no faster than allowed from the
// position the robot started at.
void expectSafeTrajectory(const SimRobot& sim, const Eigen::VectorXd& start, double startTime) {
    const auto actuators = sim.actuators();
    Eigen::VectorXd previous = start;
    double previousTime = startTime;
    for (const SimRobot::SentTarget& sent : sim.sentTargets()) {
        for (std::size_t i = 0; i < actuators.size(); ++i) {
            const auto k = static_cast<Eigen::Index>(i);
            ASSERT_GE(sent.target[k], actuators[i].minimum) << actuators[i].name;
            ASSERT_LE(sent.target[k], actuators[i].maximum) << actuators[i].name;
            const double allowed = actuators[i].maxSpeed * (sent.time - previousTime);
            ASSERT_LE(std::abs(sent.target[k] - previous[k]), allowed + 1e-9)
                << actuators[i].name << " at t=" << sent.time;
        }
        previous = sent.target;
        previousTime = sent.time;
    }
}

TEST(SafeRobot, RandomCommandStreamsNeverLeaveLimitsOrExceedMaxSpeed) {
    int targetsChecked = 0;
    for (unsigned seed = 1; seed <= 60; ++seed) {
        SimRobotConfig config;
        config.noise = 0.0;
        config.limits["jaw_open"] = {0.0, 12.0};  // tighter than the default, as configured
        config.maxSpeed["lid_left"] = 30.0;
        SimRobot sim(config);
        SafeRobot robot(sim);
        robot.connect();
        const Eigen::VectorXd start = robot.lastTarget();
        const double startTime = sim.clock().now();
        std::mt19937 random(seed);
        std::uniform_real_distribution<double> wild(-200.0, 200.0);
        std::uniform_real_distribution<double> gap(0.0, 0.08);
        std::uniform_int_distribution<int> choice(0, 9);
        for (int step = 0; step < 150; ++step) {
            Eigen::VectorXd pose(static_cast<Eigen::Index>(robot.actuators().size()));
            for (Eigen::Index k = 0; k < pose.size(); ++k) {
                pose[k] = wild(random);
            }
            if (choice(random) == 0) {
                pose[choice(random) % pose.size()] = std::numeric_limits<double>::quiet_NaN();
            }
            sim.clock().sleepFor(gap(random));
            if (choice(random) == 0) {
                robot.moveTo(pose);
            } else {
                (void)robot.command(pose);
            }
        }
        expectSafeTrajectory(sim, start, startTime);
        targetsChecked += static_cast<int>(sim.sentTargets().size());
        ASSERT_LE(sim.servoPositions()[actuatorIndex(sim, "jaw_open")], 12.0);
    }
    EXPECT_GT(targetsChecked, 9000);
}

TEST(SafeRobot, MoveToReachesTheClampedPoseAtMaximumSpeed) {
    SimRobotConfig config;
    config.noise = 0.0;
    SimRobot sim(config);
    SafeRobot robot(sim);
    robot.connect();
    Eigen::VectorXd pose = robot.neutral();
    const int jaw = actuatorIndex(sim, "jaw_open");
    pose[jaw] = 100.0;  // beyond the 20 degree end stop
    const double before = sim.clock().now();
    robot.moveTo(pose);
    EXPECT_DOUBLE_EQ(sim.servoPositions()[jaw], 20.0);
    EXPECT_DOUBLE_EQ(robot.lastTarget()[jaw], 20.0);
    // 20 degrees at 40 degrees per second cannot take less than half a second.
    EXPECT_GE(sim.sentTargets().back().time - before, 0.5 - 1e-9);
    expectSafeTrajectory(sim, robot.neutral(), before);
}

TEST(SafeRobot, RobotThatStopsAnsweringTimesOutAndReturnsToNeutralWhenBack) {
    SimRobotConfig config;
    config.noise = 0.0;
    config.timeout = 0.25;
    SimRobot sim(config);
    SafeRobot robot(sim);
    std::vector<std::string> messages;
    robot.log = [&](const std::string& m) { messages.push_back(m); };
    robot.connect();
    Eigen::VectorXd pose = robot.neutral();
    const int jaw = actuatorIndex(sim, "jaw_open");
    const int corner = actuatorIndex(sim, "lip_corner_left");
    pose[jaw] = 15.0;
    pose[corner] = -20.0;
    robot.moveTo(pose);
    ASSERT_NEAR(sim.servoPositions()[jaw], 15.0, 1e-9);

    sim.setAnswering(false);
    const double before = sim.clock().now();
    try {
        (void)robot.command(robot.neutral());
        FAIL() << "a silent robot must time out";
    } catch (const fm::Error& error) {
        EXPECT_NE(error.message().find("robot 'sim-robot' did not answer (set targets)"),
                  std::string::npos)
            << error.message();
        EXPECT_NE(error.message().find("within 250 ms"), std::string::npos) << error.message();
        EXPECT_NE(error.message().find("back to neutral once it answers"), std::string::npos);
    }
    EXPECT_NEAR(sim.clock().now() - before, 0.25, 1e-9);  // it waited the time-out, no more
    EXPECT_FALSE(robot.status().answering);
    EXPECT_THROW((void)robot.measure(), fm::Error);  // still silent: still an error

    sim.setAnswering(true);
    const Eigen::VectorXd now = robot.positions();  // the first answer triggers the return
    EXPECT_NEAR(now[jaw], 0.0, 1e-9);
    EXPECT_NEAR(now[corner], 0.0, 1e-9);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_NE(messages[0].find("answers again: returning to neutral"), std::string::npos);
    EXPECT_TRUE(robot.status().answering);
    expectSafeTrajectory(sim, robot.neutral(), 0.0);
}

TEST(SafeRobot, RefusesPosesOfTheWrongSizeAndCommandsBeforeConnect) {
    SimRobot sim;
    SafeRobot robot(sim);
    EXPECT_THROW((void)robot.command(robot.neutral()), fm::Error);
    robot.connect();
    EXPECT_THROW((void)robot.command(Eigen::VectorXd::Zero(3)), fm::Error);
    EXPECT_TRUE(sim.sentTargets().empty());
}

}  // namespace

#include "facemap/robot/playback.hpp"

namespace {

TEST(Playback, TableValuesBeyondTheLimitsAreClampedAndReported) {
    fm::robot::SimRobotConfig config;
    config.noise = 0.0;
    config.limits["jaw_open"] = {0.0, 10.0};
    fm::robot::SimRobot sim(config);
    fm::robot::SafeRobot robot(sim);
    robot.connect();
    const auto step = fm::robot::playPose(robot, "AUV11_jaw_drop@1",
                                          {{"jaw_open", 20.0}, {"lid_left", 5.0}}, 0.2);
    const int jaw = 6;
    const int lid = 4;
    EXPECT_DOUBLE_EQ(step.requested[jaw], 20.0);
    EXPECT_DOUBLE_EQ(step.commanded[jaw], 10.0);
    EXPECT_DOUBLE_EQ(step.reached[jaw], 10.0);
    EXPECT_DOUBLE_EQ(step.reached[lid], 5.0);
    EXPECT_EQ(step.clamped, std::vector<std::string>{"jaw_open"});
    EXPECT_THROW((void)fm::robot::playPose(robot, "x", {{"ear_wiggle", 1.0}}, 0.0), fm::Error);
}

}  // namespace

// The config's silent window (what the studio's tests use): silent_from seconds after the
// driver was made it stops answering for silent_for seconds, then answers again.
TEST(SimRobot, SilentWindowFromTheConfigTimesOutThenAnswers) {
    const SimRobotConfig config = fm::robot::simRobotConfigFromJson(
        nlohmann::json{{"silent_from", 0.5}, {"silent_for", 1.0}, {"timeout", 0.25}});
    EXPECT_EQ(config.silentFrom, 0.5);
    EXPECT_EQ(config.silentFor, 1.0);
    SimRobot sim(config);
    sim.connect();
    sim.clock().sleepFor(0.49);
    EXPECT_NO_THROW((void)sim.readPositions());
    sim.clock().sleepFor(0.02);  // 0.51 s: silent
    EXPECT_THROW((void)sim.readPositions(), fm::robot::DriverTimeout);
    EXPECT_NEAR(sim.clock().now(), 0.76, 1e-9);  // the call waited its time-out
    sim.clock().sleepFor(0.73);                  // 1.49 s: still silent
    EXPECT_THROW((void)sim.moving(), fm::robot::DriverTimeout);
    sim.clock().sleepFor(0.01);  // 1.75 s: past 1.5, it answers
    EXPECT_NO_THROW((void)sim.readPositions());
    // Unknown keys still name the known ones, silent_* among them.
    try {
        (void)fm::robot::simRobotConfigFromJson(nlohmann::json{{"silence", 1}});
        FAIL() << "an unknown key must be refused";
    } catch (const fm::Error& error) {
        EXPECT_NE(std::string(error.what()).find("silent_from, silent_for"), std::string::npos)
            << error.what();
    }
}
