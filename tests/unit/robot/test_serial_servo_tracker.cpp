// Recording a servo face that measures nothing itself: the serial-servo driver against a
// simulated Maestro on a pseudo-terminal, paired with a simulated tracking program that
// streams marker positions over TCP, computed from the servo positions it reads from the
// simulated controller through a lagging skin, with noise. Also the stream's failures as a
// user meets them: malformed lines, wrong marker counts, a silent tracker, a restarted one.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <random>
#include <thread>

#include "facemap/io/documents.hpp"
#include "facemap/robot/recording.hpp"
#include "facemap/robot/safe_robot.hpp"
#include "facemap_cli.hpp"
#include "maestro_driver.hpp"
#include "maestro_simulator.hpp"
#include "marker_stream_server.hpp"
#include "servo_test_config.hpp"

namespace {

using fm::Positions;
using fm::robot::MaestroDriver;

const std::vector<std::string> kMarkers{"nose", "lip_lower", "chin", "corner_left", "corner_right"};

// Where the markers are for a jaw servo (channel 0) and a lip-corner servo (channel 3), in
// microseconds: the chin drops 4 mm per 100 us of jaw, the corner moves out and up.
Positions faceAt(double jawUs, double cornerUs) {
    const double j = jawUs - 1500.0;
    const double c = cornerUs - 1500.0;
    Positions p(5, 3);
    p << 0, 30, 50,                          // nose: on no servo
        0, -40 - 0.02 * j, 45 - 0.005 * j,   // lower lip
        0, -60 - 0.04 * j, 40 - 0.01 * j,    // chin
        25 + 0.01 * c, -35 + 0.015 * c, 44,  // left lip corner
        -25, -35, 44;                        // right lip corner: no servo
    return p;
}

// The tracking program's view: a skin that follows the servos with a time constant, noise.
class ServoFace {
  public:
    ServoFace(MaestroSimulator& device, double tau, double noise)
        : device_(device), tau_(tau), noise_(noise) {}
    Positions frame(double elapsed) {
        std::lock_guard lock(mutex_);
        const double jaw = device_.position(0) / 4.0;
        const double corner = device_.position(3) / 4.0;
        const double follow = 1.0 - std::exp(-elapsed / tau_);
        skinJaw_ += (jaw - skinJaw_) * follow;
        skinCorner_ += (corner - skinCorner_) * follow;
        Positions p = faceAt(skinJaw_, skinCorner_);
        for (Eigen::Index i = 0; i < p.size(); ++i) {
            p.data()[i] += noise_ * gauss_(random_);
        }
        return p;
    }

  private:
    MaestroSimulator& device_;
    double tau_;
    double noise_;
    double skinJaw_ = 1500.0;
    double skinCorner_ = 1500.0;
    std::mutex mutex_;
    std::mt19937_64 random_{5};
    std::normal_distribution<double> gauss_{0.0, 1.0};
};

nlohmann::json configFor(const std::string& port, const std::string& tracker) {
    nlohmann::json config = twoServoConfig(port);
    config["tracker"] = {{"address", tracker}, {"timeout_ms", 1000}};
    return config;
}

void expectMatchesGeometry(const fm::ExpressionSet& set, double tolerance) {
    const Positions neutral = faceAt(1500.0, 1500.0);
    for (const fm::Expression& e : set.expressions) {
        const Positions exact = faceAt(e.parameters[0], e.parameters[1]) - neutral;
        const Positions measured = e.positions - set.neutral;
        EXPECT_GT(exact.cwiseAbs().maxCoeff(), 1.5);  // the smallest pose moves 1.9 mm
        EXPECT_LT((measured - exact).cwiseAbs().maxCoeff(), tolerance)
            << set.label(static_cast<int>(&e - set.expressions.data()));
    }
}

TEST(SerialServoTracker, RecordsTheMeasuredDisplacementsWithinTheNoise) {
    MaestroSimulator device;
    ServoFace face(device, 0.06, 0.05);
    MarkerStreamServer tracker(kMarkers, [&](double elapsed) { return face.frame(elapsed); });
    MaestroDriver driver(
        fm::robot::maestroConfigFromJson(configFor(device.path(), tracker.address())));
    EXPECT_TRUE(driver.canMeasure());
    fm::robot::SafeRobot robot(driver);
    fm::robot::RecordingOptions options;
    options.intensities = {0.5, 1.0};
    options.samples = 6;
    const fm::robot::RobotRecording recording = fm::robot::recordExpressions(robot, options);
    ASSERT_EQ(recording.expressions.size(), 4);
    EXPECT_EQ(recording.expressions.label(1), "jaw_open@1800");
    EXPECT_EQ(recording.face.vertexCount(), 5);
    EXPECT_EQ(recording.tracker, tracker.address());
    EXPECT_NEAR(recording.sampleStd, 0.05, 0.012);
    expectMatchesGeometry(recording.expressions, recording.noiseFloor);
    EXPECT_GT(recording.settleSeconds, 5 * 0.25);
    // Back at neutral, and the face's metadata names the markers.
    EXPECT_EQ(device.target(0), 6000);
    EXPECT_EQ(device.target(3), 6000);
    EXPECT_EQ(recording.face.metadata.at("markers"),
              "nose lip_lower chin corner_left corner_right");
    EXPECT_NE(robot.status().tracker.find("marker tracker " + tracker.address() +
                                          ": connected, 5 markers"),
              std::string::npos)
        << robot.status().tracker;
}

TEST(SerialServoTracker, FacemapRobotRecordWritesTheMeasuredSet) {
    MaestroSimulator device;
    ServoFace face(device, 0.06, 0.05);
    MarkerStreamServer tracker(kMarkers, [&](double elapsed) { return face.frame(elapsed); });
    const std::string output = std::string(FACEMAP_BINARY_DIR) + "/tests/servo-face-recorded.json";
    std::filesystem::remove(output);
    nlohmann::json config = configFor(device.path(), tracker.address());
    config["tracker"] = tracker.address();  // the short form
    const fm::test::CommandResult run =
        fm::test::runFacemap("robot record --driver serial-servo --samples 6 --config '" +
                             config.dump() + "' -o " + output);
    std::cout << run.output;  // what a user sees, in the test log
    ASSERT_EQ(run.exit, 0) << run.output;
    EXPECT_NE(run.output.find("recorded 8 expressions of serial-servo in 9 poses (5 markers)"),
              std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find("markers from marker tracker " + tracker.address()),
              std::string::npos)
        << run.output;
    const fm::ExpressionSet set = fm::io::loadExpressionSet(output);
    ASSERT_EQ(set.size(), 8);
    EXPECT_EQ(set.label(3), "jaw_open@1800");
    EXPECT_GT(set.measurementNoise, 0.0);
    expectMatchesGeometry(set, set.measurementNoise);
}

fm::robot::TrackerLinkConfig linkTo(const std::string& address, int timeoutMs) {
    return fm::robot::trackerLinkFromJson(
        nlohmann::json{{"address", address}, {"timeout_ms", timeoutMs}}, "test", "/tracker");
}

Positions stillFace(double) {
    return faceAt(1500.0, 1500.0);
}

TEST(SerialServoTracker, MalformedLinesAndWrongCountsAreErrorsNamingLineAndField) {
    MarkerStreamServer server(kMarkers, stillFace);
    auto tracker = fm::robot::makeStreamTracker(linkTo(server.address(), 2000));
    tracker->connect();
    EXPECT_EQ(tracker->markerCount(), 5);
    (void)tracker->measure();
    server.inject("1e9 0 30 50 0 -40 oops 0 -60 40 25 -35 44 -25 -35 44\n");
    const std::string origin = "marker tracker " + server.address();
    bool failed = false;
    for (int i = 0; i < 50 && !failed; ++i) {
        try {
            (void)tracker->measure();
        } catch (const fm::Error& error) {
            failed = true;
            EXPECT_EQ(error.where().file, origin);
            EXPECT_GT(error.where().line, 2);
            EXPECT_EQ(error.where().field, "7");
            EXPECT_NE(error.message().find("coordinate z of marker 'lip_lower' 'oops'"),
                      std::string::npos)
                << error.what();
        }
    }
    EXPECT_TRUE(failed);
    EXPECT_NO_THROW((void)tracker->measure());  // the stream goes on after the bad line

    // A tracking program whose header names three markers but sends five.
    server.setGreeting("markers nose chin corner_left\n");
    auto wrong = fm::robot::makeStreamTracker(linkTo(server.address(), 2000));
    try {
        (void)wrong->measure();
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().line, 2);
        EXPECT_NE(error.message().find("a frame has 16 fields, expected 10"), std::string::npos)
            << error.what();
        EXPECT_NE(error.message().find("too many markers"), std::string::npos);
    }
}

TEST(SerialServoTracker, SilentTrackerTimesOutNamingItsAddressThenComesBack) {
    MarkerStreamServer server(kMarkers, stillFace);
    auto tracker = fm::robot::makeStreamTracker(linkTo(server.address(), 300));
    (void)tracker->measure();
    server.setSending(false);
    // A frame sent just before the silence may still be on its way: a few tries.
    std::string message;
    for (int i = 0; i < 3 && message.empty(); ++i) {
        try {
            (void)tracker->measure();
        } catch (const fm::robot::TrackerTimeout& timeout) {
            message = timeout.what();
        }
    }
    // Two header lines, then one line per frame.
    EXPECT_EQ(message, "marker tracker " + server.address() +
                           ": sent no frame within 300 ms (the last frame was line " +
                           std::to_string(2 + server.framesSent()) + ")")
        << message;
    server.setSending(true);
    EXPECT_EQ(tracker->measure().positions.rows(), 5);

    // The tracking program is restarted: the connection closes, then nobody listens.
    server.stopListening();
    EXPECT_THROW(
        {
            for (int i = 0; i < 100; ++i) {
                (void)tracker->measure();
            }
        },
        fm::Error);
    try {
        (void)tracker->measure();
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_NE(std::string(error.what())
                      .find("marker tracker " + server.address() + ": cannot connect"),
                  std::string::npos)
            << error.what();
    }
    server.listenAgain();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const fm::robot::MarkerFrame frame = tracker->measure();
    EXPECT_EQ(frame.positions.rows(), 5);
    EXPECT_EQ(tracker->connections(), 2);
    EXPECT_EQ(server.accepted(), 2);
}

TEST(SerialServoTracker, TrackerFallingSilentDuringRecordingLeavesTheFaceAtNeutral) {
    MaestroSimulator device;
    ServoFace face(device, 0.03, 0.02);
    std::atomic<MarkerStreamServer*> self{nullptr};
    MarkerStreamServer tracker(kMarkers, [&](double elapsed) {
        // The camera loses sight of the face once the jaw opens wide.
        if (device.target(0) >= 7000 && self != nullptr) {
            self.load()->setSending(false);
        }
        return face.frame(elapsed);
    });
    self = &tracker;
    nlohmann::json config = configFor(device.path(), tracker.address());
    config["tracker"]["timeout_ms"] = 400;
    MaestroDriver driver(fm::robot::maestroConfigFromJson(config));
    fm::robot::SafeRobot robot(driver);
    fm::robot::RecordingOptions options;
    options.actuators = {"jaw_open"};
    options.intensities = {1.0};
    options.samples = 3;
    try {
        (void)fm::robot::recordExpressions(robot, options);
        FAIL();
    } catch (const fm::robot::TrackerTimeout& timeout) {
        EXPECT_NE(std::string(timeout.what())
                      .find("marker tracker " + tracker.address() + ": sent no frame within 400"),
                  std::string::npos)
            << timeout.what();
    }
    EXPECT_EQ(device.target(0), 6000);
    EXPECT_NE(robot.status().tracker.find("sent no frame"), std::string::npos);
}

TEST(SerialServoTracker, StreamOverASerialPort) {
    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(grantpt(master), 0);
    ASSERT_EQ(unlockpt(master), 0);
    termios raw{};
    tcgetattr(master, &raw);
    cfmakeraw(&raw);
    tcsetattr(master, TCSANOW, &raw);
    const std::string path = ptsname(master);
    std::atomic<bool> stop{false};
    std::thread writer([&] {
        for (int i = 0; !stop; ++i) {
            // The header again now and then: a reader that opens late still gets it.
            const std::string text = (i % 5 == 0 ? std::string("markers a b\n") : std::string()) +
                                     std::to_string(i * 0.01) + " 1 2 3 4 5 " + std::to_string(i) +
                                     "\n";
            (void)!write(master, text.data(), text.size());
            usleep(10000);
        }
    });
    auto tracker = fm::robot::makeStreamTracker(linkTo("serial:" + path, 2000));
    tracker->connect();
    const fm::robot::MarkerFrame first = tracker->measure();
    const fm::robot::MarkerFrame second = tracker->measure();
    stop = true;
    writer.join();
    close(master);
    EXPECT_EQ(tracker->markerNames(), (std::vector<std::string>{"a", "b"}));
    EXPECT_DOUBLE_EQ(first.positions(1, 1), 5.0);
    EXPECT_GT(second.positions(1, 2), first.positions(1, 2));  // a newer frame
    EXPECT_GT(second.time, first.time);
}

TEST(SerialServoTracker, TrackerSettingErrorsNameTheField) {
    auto fieldOf = [](const nlohmann::json& tracker) {
        nlohmann::json config = configFor("/dev/null", "tcp://127.0.0.1:1");
        config["tracker"] = tracker;
        try {
            (void)fm::robot::maestroConfigFromJson(config);
        } catch (const fm::Error& error) {
            return error.where().field;
        }
        return std::string("no error");
    };
    EXPECT_EQ(fieldOf("nonsense"), "/tracker");
    EXPECT_EQ(fieldOf("tcp://host:99999"), "/tracker");
    EXPECT_EQ(fieldOf(42), "/tracker");
    EXPECT_EQ(fieldOf({{"address", "tcp://:5"}}), "/tracker/address");
    EXPECT_EQ(fieldOf({{"adress", "tcp://x:5"}}), "/tracker/adress");
    EXPECT_EQ(fieldOf({{"address", "serial:"}}), "/tracker/address");
    const auto link = linkTo("localhost:5555", 250);
    EXPECT_EQ(link.address(), "tcp://localhost:5555");
    EXPECT_EQ(link.timeoutMs, 250);
    EXPECT_EQ(fieldOf({{"address", "pipe:"}}), "/tracker/address");
    EXPECT_EQ(linkTo("pipe:/tmp/markers.fifo", 250).address(), "pipe:/tmp/markers.fifo");
    // No tracker: the driver still cannot measure, and says how to give it one.
    nlohmann::json plain = configFor("/dev/null", "");
    plain.erase("tracker");
    MaestroDriver driver(fm::robot::maestroConfigFromJson(plain));
    EXPECT_FALSE(driver.canMeasure());
    EXPECT_EQ(driver.markerTracker(), nullptr);
    try {
        (void)driver.measureMarkers();
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_NE(error.message().find("set \"tracker\""), std::string::npos);
    }
    // An address nobody listens on: a clear error at connect, not a hang.
    auto nobody = fm::robot::makeStreamTracker(linkTo("tcp://127.0.0.1:1", 500));
    EXPECT_THROW(nobody->connect(), fm::Error);
}

}  // namespace
