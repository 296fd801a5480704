// The serial-servo driver (Pololu Maestro compact protocol over QtSerialPort) against a
// simulated Maestro on a pseudo-terminal: the bytes on the wire, positions, moving state,
// error flags, the safety layer on top, and a controller that stops answering.

#include <gtest/gtest.h>

#include "facemap/robot/maestro_protocol.hpp"
#include "facemap/robot/safe_robot.hpp"
#include "maestro_driver.hpp"
#include "maestro_simulator.hpp"
#include "servo_test_config.hpp"

namespace {

using fm::robot::MaestroDriver;

nlohmann::json configFor(const std::string& port) {
    return twoServoConfig(port);
}

TEST(SerialServo, ConnectSetsDeviceSpeedLimitsAndReadsPositions) {
    MaestroSimulator device;
    MaestroDriver driver(fm::robot::maestroConfigFromJson(configFor(device.path())));
    driver.connect();
    const Eigen::VectorXd positions = driver.readPositions();
    EXPECT_DOUBLE_EQ(positions[0], 1500.0);
    EXPECT_DOUBLE_EQ(positions[1], 1500.0);
    // 2000 us/s = 80 quarter-us per 10 ms; 4000 us/s = 160.
    EXPECT_EQ(device.speed(0), 80);
    EXPECT_EQ(device.speed(3), 160);
    const std::vector<std::uint8_t> wire = device.received();
    ASSERT_GE(wire.size(), 12u);
    EXPECT_EQ(std::vector<std::uint8_t>(wire.begin(), wire.begin() + 4),
              (std::vector<std::uint8_t>{0x87, 0, 80, 0}));
    EXPECT_EQ(std::vector<std::uint8_t>(wire.begin() + 8, wire.begin() + 12),
              (std::vector<std::uint8_t>{0x90, 0, 0x90, 3}));
}

TEST(SerialServo, SafeRobotMovesServosWithinLimitsAndWaitsForThem) {
    MaestroSimulator device;
    MaestroDriver driver(fm::robot::maestroConfigFromJson(configFor(device.path())));
    fm::robot::SafeRobot robot(driver);
    robot.connect();
    Eigen::VectorXd pose(2);
    pose << 1700.0, 5000.0;  // the lip corner far beyond its 2000 us limit
    robot.moveTo(pose);
    EXPECT_EQ(device.target(0), 6800);  // 1700 us
    EXPECT_EQ(device.target(3), 8000);  // clamped to 2000 us
    EXPECT_NEAR(device.position(0), 6800, 1);
    EXPECT_FALSE(driver.moving());
    const Eigen::VectorXd now = robot.positions();
    EXPECT_NEAR(now[0], 1700.0, 0.25);
    EXPECT_NEAR(now[1], 2000.0, 0.25);
    // Every set-target on the wire stayed within the channel's limits.
    const std::vector<std::uint8_t> wire = device.received();
    int targets = 0;
    for (std::size_t i = 0; i + 3 < wire.size(); ++i) {
        if (wire[i] == 0x84 && (wire[i + 1] == 0 || wire[i + 1] == 3)) {
            const int value = fm::robot::maestro::decodeSevenBitPair(wire[i + 2], wire[i + 3]);
            EXPECT_GE(value, wire[i + 1] == 0 ? 4800 : 4000);
            EXPECT_LE(value, wire[i + 1] == 0 ? 7200 : 8000);
            ++targets;
            i += 3;
        }
    }
    EXPECT_GT(targets, 4);  // rate-limited: several steps, not one jump
}

TEST(SerialServo, ErrorFlagsAreReadAndCleared) {
    MaestroSimulator device;
    MaestroDriver driver(fm::robot::maestroConfigFromJson(configFor(device.path())));
    driver.connect();
    device.setErrorBits(0x0012);
    EXPECT_EQ(driver.readErrors(),
              (std::vector<std::string>{"serial overrun error", "serial protocol error"}));
    EXPECT_TRUE(driver.readErrors().empty());
}

TEST(SerialServo, SilentControllerTimesOutAndGoesToNeutralWhenBack) {
    MaestroSimulator device;
    MaestroDriver driver(fm::robot::maestroConfigFromJson(configFor(device.path())));
    fm::robot::SafeRobot robot(driver);
    robot.connect();
    Eigen::VectorXd pose(2);
    pose << 1750.0, 1200.0;
    robot.moveTo(pose);
    ASSERT_EQ(device.target(0), 7000);

    device.setAnswering(false);
    try {
        (void)driver.readPositions();
        FAIL() << "a silent controller must time out";
    } catch (const fm::robot::DriverTimeout& timeout) {
        EXPECT_NE(timeout.message().find("no answer on " + device.path() + " within 1000 ms"),
                  std::string::npos)
            << timeout.message();
        EXPECT_NE(timeout.message().find("get position (0x90) of channel 0"), std::string::npos);
    }
    try {
        (void)robot.positions();
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_NE(error.message().find("robot 'serial-servo' did not answer"), std::string::npos)
            << error.message();
    }
    EXPECT_GT(device.commandsIgnored(), 0);

    device.setAnswering(true);
    const Eigen::VectorXd back = robot.positions();
    EXPECT_EQ(device.target(0), 6000);  // neutral, 1500 us
    EXPECT_EQ(device.target(3), 6000);
    EXPECT_NEAR(back[0], 1500.0, 0.25);
}

TEST(SerialServo, BadConfigAndMissingPort) {
    EXPECT_THROW((void)fm::robot::maestroConfigFromJson({{"channels", nlohmann::json::array()}}),
                 fm::Error);
    try {
        (void)fm::robot::maestroConfigFromJson(
            {{"port", "/dev/null"}, {"channels", {{{"channel", 30}, {"name", "x"}}}}});
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().field, "/channels/0/channel");
    }
    auto config = configFor("/dev/no-such-maestro");
    MaestroDriver driver(fm::robot::maestroConfigFromJson(config));
    EXPECT_THROW(driver.connect(), fm::Error);
    EXPECT_FALSE(driver.canMeasure());
}

}  // namespace
