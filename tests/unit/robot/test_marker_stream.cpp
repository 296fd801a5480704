// The marker stream protocol and the tracker that reads it (no Qt: a scripted line source),
// waiting for tracked markers to stop moving, and recording a face whose driver measures
// nothing itself but is paired with a tracker.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <random>
#include <thread>

#include "facemap/robot/pipe_line_source.hpp"
#include "facemap/robot/recording.hpp"
#include "facemap/robot/tracker_stream.hpp"
#include "sim_robot.hpp"

namespace {

using fm::Positions;
using fm::robot::MarkerFrame;
using fm::robot::MarkerStreamParser;

fm::Error errorOf(MarkerStreamParser& parser, const std::string& line) {
    try {
        (void)parser.parseLine(line);
    } catch (const fm::Error& error) {
        return error;
    }
    ADD_FAILURE() << "no error for '" << line << "'";
    return fm::Error("none");
}

MarkerStreamParser withHeader() {
    MarkerStreamParser parser("marker tracker tcp://tracker:5555");
    (void)parser.parseLine("markers chin lip");
    return parser;
}

TEST(MarkerStream, ReadsHeaderTrianglesAndFrames) {
    MarkerStreamParser parser("test");
    EXPECT_FALSE(parser.parseLine("# from an OpenCV script"));
    EXPECT_FALSE(parser.parseLine(""));
    EXPECT_FALSE(parser.parseLine("markers  chin\tlip nose\r"));
    EXPECT_FALSE(parser.parseLine("triangles 0 1 2"));
    ASSERT_TRUE(parser.hasHeader());
    EXPECT_EQ(parser.markerNames(), (std::vector<std::string>{"chin", "lip", "nose"}));
    ASSERT_EQ(parser.triangles().size(), 1u);
    EXPECT_EQ(parser.triangles()[0], (fm::Triangle{0, 1, 2}));
    const auto frame = parser.parseLine("0.25 1 2 3 -4.5 5e-1 6 nan nan nan\r");
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->line, 5);
    EXPECT_DOUBLE_EQ(frame->time, 0.25);
    EXPECT_DOUBLE_EQ(frame->positions(1, 0), -4.5);
    EXPECT_DOUBLE_EQ(frame->positions(1, 1), 0.5);
    EXPECT_TRUE(std::isnan(frame->positions(2, 2)));  // a lost marker
    // The same header again (a tracker repeating it) is fine.
    EXPECT_FALSE(parser.parseLine("markers chin lip nose"));
    // What a tracking program writes reads back.
    Positions positions(3, 3);
    positions << 0.1, -2, 3.25, 1e-7, 5, 6, 7, 8, 123456.789;
    const auto back =
        parser.parseLine(fm::robot::formatMarkerFrame(1.5, positions)
                             .substr(0, fm::robot::formatMarkerFrame(1.5, positions).size() - 1));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->positions, positions);
    EXPECT_EQ(fm::robot::formatMarkerHeader({"a", "b"}), "markers a b\n");
}

TEST(MarkerStream, ErrorsNameTheLineAndTheField) {
    {
        MarkerStreamParser parser = withHeader();
        (void)parser.parseLine("0 1 2 3 4 5 6");
        const fm::Error error = errorOf(parser, "0.1 1 2 3 4 five 6");
        EXPECT_EQ(error.where().file, "marker tracker tcp://tracker:5555");
        EXPECT_EQ(error.where().line, 3);
        EXPECT_EQ(error.where().field, "6");
        EXPECT_NE(error.message().find("coordinate y of marker 'lip' 'five' is not a number"),
                  std::string::npos)
            << error.what();
    }
    {
        MarkerStreamParser parser = withHeader();
        const fm::Error error = errorOf(parser, "0 1 2 3 4");
        EXPECT_EQ(error.where().line, 2);
        EXPECT_NE(error.message().find("has 5 fields, expected 7"), std::string::npos)
            << error.what();
        EXPECT_NE(error.message().find("too few markers"), std::string::npos);
        const fm::Error more = errorOf(parser, "0 1 2 3 4 5 6 7 8 9");
        EXPECT_EQ(more.where().line, 3);
        EXPECT_EQ(more.where().field, "8");  // the first field too many
        EXPECT_NE(more.message().find("too many markers"), std::string::npos);
    }
    {
        MarkerStreamParser parser("p");
        const fm::Error error = errorOf(parser, "0 1 2 3");
        EXPECT_EQ(error.where().line, 1);
        EXPECT_NE(error.message().find("before the 'markers' header"), std::string::npos);
    }
    {
        MarkerStreamParser parser = withHeader();
        (void)parser.parseLine("2 1 2 3 4 5 6");
        const fm::Error error = errorOf(parser, "1.5 1 2 3 4 5 6");
        EXPECT_EQ(error.where().field, "1");
        EXPECT_NE(error.message().find("before the previous frame's time"), std::string::npos);
        EXPECT_EQ(errorOf(parser, "3 1 2 3 4 inf 6").where().field, "6");
        EXPECT_EQ(errorOf(parser, "t 1 2 3 4 5 6").where().field, "1");
        EXPECT_NE(errorOf(parser, "markers chin nose").message().find("changed"),
                  std::string::npos);
        EXPECT_EQ(errorOf(parser, "triangles 0 1 2").where().field, "4");  // index 2 of 2 markers
        EXPECT_EQ(errorOf(parser, "triangles 0 1").where().field, "3");
    }
    {
        MarkerStreamParser parser("p");
        EXPECT_EQ(errorOf(parser, "markers a b a").where().field, "4");
        EXPECT_EQ(errorOf(parser, "markers").where().field, "1");
    }
}

// Lines a test hands out; silence is an empty queue, a closed connection is `closed`.
class ScriptedSource final : public fm::robot::LineSource {
  public:
    std::deque<std::string> lines;
    std::vector<std::string> greeting{"markers a b"};
    bool closed = false;
    bool closeWhenEmpty = false;  // the other side hangs up once it has sent its lines
    bool refuse = false;
    int opens = 0;

    [[nodiscard]] std::string address() const override { return "script:test"; }
    void open(double) override {
        if (refuse) {
            throw fm::Error::inFile("marker tracker script:test", "cannot connect: refused");
        }
        ++opens;
        closed = false;
        lines.insert(lines.begin(), greeting.begin(), greeting.end());
    }
    void close() override {}
    [[nodiscard]] bool isOpen() const override { return !closed || !lines.empty(); }
    [[nodiscard]] std::optional<std::string> readLine(double) override {
        if (lines.empty()) {
            closed = closed || closeWhenEmpty;
            return std::nullopt;
        }
        std::string line = lines.front();
        lines.pop_front();
        return line;
    }
};

TEST(StreamMarkerTracker, GivesTheNewestFrameAndTimesOutNamingTheAddress) {
    auto owned = std::make_unique<ScriptedSource>();
    ScriptedSource& source = *owned;
    fm::robot::StreamMarkerTracker tracker(std::move(owned), 0.05);
    tracker.connect();
    EXPECT_EQ(tracker.markerNames(), (std::vector<std::string>{"a", "b"}));
    source.lines = {"0.0 1 1 1 2 2 2", "0.1 3 3 3 4 4 4", "# late"};
    const MarkerFrame frame = tracker.measure();
    EXPECT_DOUBLE_EQ(frame.time, 0.1);  // the older frame was waiting too: dropped
    EXPECT_DOUBLE_EQ(frame.positions(1, 2), 4.0);
    EXPECT_EQ(frame.line, 3);
    try {
        (void)tracker.measure();  // nothing new: the same frame is not given twice
        FAIL();
    } catch (const fm::robot::TrackerTimeout& timeout) {
        EXPECT_EQ(std::string(timeout.what()),
                  "marker tracker script:test: sent no frame within 50 ms (the last frame was "
                  "line 3)");
    }
    EXPECT_NE(tracker.status().find("sent no frame"), std::string::npos);
    source.lines = {"0.2 5 5 5 6 6 6"};
    EXPECT_DOUBLE_EQ(tracker.measure().time, 0.2);  // silent, then back: measured again
    EXPECT_NE(tracker.status().find("connected, 2 markers, 2 frames"), std::string::npos);
    source.lines = {"0.3 5 5 5"};
    EXPECT_THROW((void)tracker.measure(), fm::Error);
}

TEST(StreamMarkerTracker, ReconnectsWhenClosedAndRefusesOtherMarkers) {
    auto owned = std::make_unique<ScriptedSource>();
    ScriptedSource& source = *owned;
    fm::robot::StreamMarkerTracker tracker(std::move(owned), 0.05);
    source.lines = {"0 1 1 1 2 2 2"};
    EXPECT_DOUBLE_EQ(tracker.measure().time, 0.0);  // measure connects first
    source.closeWhenEmpty = true;
    try {
        (void)tracker.measure();
        FAIL();
    } catch (const fm::robot::TrackerTimeout& error) {
        EXPECT_NE(std::string(error.what()).find("closed the connection"), std::string::npos);
    }
    EXPECT_FALSE(tracker.connected());
    source.closeWhenEmpty = false;
    source.refuse = true;
    EXPECT_THROW((void)tracker.measure(), fm::Error);
    source.refuse = false;
    source.lines = {"0.0 7 7 7 8 8 8"};  // a restarted tracker: its clock starts again
    EXPECT_DOUBLE_EQ(tracker.measure().positions(0, 0), 7.0);
    EXPECT_EQ(source.opens, 2);
    source.closed = true;
    (void)source.readLine(0);
    source.greeting = {"markers a c"};
    source.lines.clear();
    try {
        (void)tracker.measure();
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_NE(error.message().find("other markers than before (they were: a b)"),
                  std::string::npos)
            << error.what();
    }
}

// Markers that approach their place exponentially (a soft skin after the servos stopped),
// one frame per 10 ms of simulated time, with Gaussian noise.
class ApproachingTracker final : public fm::robot::MarkerTracker {
  public:
    ApproachingTracker(fm::robot::Clock& clock, double tau, double noise, bool drifting = false)
        : clock_(clock), tau_(tau), noise_(noise), drifting_(drifting) {}
    Positions exactAt(double t) const {
        Positions p(3, 3);
        const double offset = drifting_ ? 0.5 * t : 10.0 * std::exp(-t / tau_);
        p << 0, 0, 0, 1 + offset, 2, 3, 4, 5 - 0.5 * offset, 6;
        return p;
    }
    [[nodiscard]] std::string address() const override { return "sim:approach"; }
    void connect() override {}
    void disconnect() override {}
    [[nodiscard]] bool connected() const override { return true; }
    [[nodiscard]] const std::vector<std::string>& markerNames() const override { return names_; }
    [[nodiscard]] std::vector<fm::Triangle> triangles() const override { return {}; }
    [[nodiscard]] MarkerFrame measure() override {
        clock_.sleepFor(0.01);
        MarkerFrame frame;
        frame.time = clock_.now();
        frame.positions = exactAt(frame.time);
        for (Eigen::Index i = 0; i < frame.positions.size(); ++i) {
            frame.positions.data()[i] += noise_ * gauss_(random_);
        }
        return frame;
    }
    [[nodiscard]] double timeout() const override { return 1.0; }
    [[nodiscard]] std::string status() const override { return "ok"; }

  private:
    fm::robot::Clock& clock_;
    double tau_;
    double noise_;
    bool drifting_;
    std::vector<std::string> names_{"still", "lip", "chin"};
    std::mt19937_64 random_{3};
    std::normal_distribution<double> gauss_{0.0, 1.0};
};

TEST(WaitForStillMarkers, WaitsUntilTheMarkersStopWithinTheNoise) {
    fm::robot::ManualClock clock;
    ApproachingTracker tracker(clock, 0.1, 0.05);
    const fm::robot::MarkerSettleResult settled = fm::robot::waitForStillMarkers(tracker, clock);
    // The offset 10 exp(-t / 0.1) falls below the floor 5 * 0.05 * sqrt(2 / 4) = 0.18 after
    // about 0.4 s; a fixed wait for the servos (0.1 s) would leave 3.7 mm.
    EXPECT_GT(settled.seconds, 0.35);
    EXPECT_LT(settled.seconds, 1.0);
    EXPECT_NEAR(settled.noiseStd, 0.05, 0.015);
    EXPECT_LE(settled.largestChange, settled.floor);
    EXPECT_LT(10.0 * std::exp(-clock.now() / 0.1), settled.floor);
    // Noise-free, the tolerance is the floor.
    fm::robot::ManualClock quietClock;
    ApproachingTracker quiet(quietClock, 0.1, 0.0);
    fm::robot::MarkerSettleOptions options;
    options.tolerance = 1e-3;
    const auto exact = fm::robot::waitForStillMarkers(quiet, quietClock, options);
    EXPECT_DOUBLE_EQ(exact.floor, 1e-3);
    EXPECT_LT(10.0 * std::exp(-quietClock.now() / 0.1), 2e-3);
}

TEST(WaitForStillMarkers, MarkersThatKeepMovingTimeOutNamingTheMarker) {
    fm::robot::ManualClock clock;
    ApproachingTracker tracker(clock, 0.1, 0.01, true);
    fm::robot::MarkerSettleOptions options;
    options.timeout = 2.0;
    try {
        (void)fm::robot::waitForStillMarkers(tracker, clock, options);
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().file, "marker tracker sim:approach");
        EXPECT_NE(
            error.message().find("did not stop moving within 2 s: marker 'lip' still moved 0.1"),
            std::string::npos);
        EXPECT_NE(error.message().find("above the noise floor 0.0"), std::string::npos)
            << error.what();
    }
    EXPECT_GT(clock.now(), 2.0);
    options.window = 0;
    EXPECT_THROW((void)fm::robot::waitForStillMarkers(tracker, clock, options), fm::Error);
}

// A face that measures nothing itself (canMeasure false): a simulated robot's servos, and a
// tracker that sees its markers through a soft skin that lags the servos (time constant tau).
class SkinTracker final : public fm::robot::MarkerTracker {
  public:
    SkinTracker(fm::robot::SimRobot& sim, double tau, double noise)
        : sim_(sim), tau_(tau), noise_(noise), skin_(Eigen::VectorXd::Zero(9)) {
        for (int v = 0; v < sim.markerMesh().vertexCount(); ++v) {
            names_.push_back("m" + std::to_string(v));
        }
    }
    [[nodiscard]] std::string address() const override { return "sim:skin"; }
    void connect() override { connected_ = true; }
    void disconnect() override { connected_ = false; }
    [[nodiscard]] bool connected() const override { return connected_; }
    [[nodiscard]] const std::vector<std::string>& markerNames() const override { return names_; }
    [[nodiscard]] std::vector<fm::Triangle> triangles() const override {
        return sim_.markerMesh().triangles;
    }
    [[nodiscard]] MarkerFrame measure() override {
        sim_.clock().sleepFor(0.01);
        follow();
        MarkerFrame frame;
        frame.time = sim_.clock().now();
        frame.positions = sim_.markersAt(skin_);
        for (Eigen::Index i = 0; i < frame.positions.size(); ++i) {
            frame.positions.data()[i] += noise_ * gauss_(random_);
        }
        return frame;
    }
    [[nodiscard]] double timeout() const override { return 1.0; }
    [[nodiscard]] std::string status() const override { return "ok"; }
    // The skin moves whether or not anyone looks: the driver calls this on every command.
    void follow() {
        const double now = sim_.clock().now();
        const Eigen::VectorXd servos = sim_.readPositions();
        skin_ += (servos - skin_) * (1.0 - std::exp(-(now - last_) / tau_));
        last_ = now;
    }

  private:
    fm::robot::SimRobot& sim_;
    double tau_;
    double noise_;
    Eigen::VectorXd skin_;
    double last_ = 0.0;
    bool connected_ = false;
    std::vector<std::string> names_;
    std::mt19937_64 random_{11};
    std::normal_distribution<double> gauss_{0.0, 1.0};
};

class TrackedServos final : public fm::robot::RobotDriver {
  public:
    TrackedServos(fm::robot::SimRobot& sim, SkinTracker& tracker) : sim_(sim), tracker_(tracker) {}
    [[nodiscard]] std::string name() const override { return "tracked-servos"; }
    [[nodiscard]] std::vector<fm::robot::Actuator> actuators() const override {
        return sim_.actuators();
    }
    [[nodiscard]] fm::robot::Clock& clock() override { return sim_.clock(); }
    void connect() override { sim_.connect(); }
    void disconnect() override { sim_.disconnect(); }
    [[nodiscard]] bool connected() const override { return sim_.connected(); }
    void sendTargets(const Eigen::VectorXd& targets) override {
        tracker_.follow();
        sim_.sendTargets(targets);
    }
    [[nodiscard]] Eigen::VectorXd readPositions() override {
        tracker_.follow();
        return sim_.readPositions();
    }
    [[nodiscard]] bool moving() override {
        tracker_.follow();
        return sim_.moving();
    }
    [[nodiscard]] std::vector<std::string> readErrors() override { return {}; }
    [[nodiscard]] bool canMeasure() const override { return false; }
    [[nodiscard]] Positions measureMarkers() override { throw fm::Error("no sensor"); }
    [[nodiscard]] fm::Mesh markerMesh() const override { return {}; }
    [[nodiscard]] fm::robot::MarkerTracker* markerTracker() override { return &tracker_; }

  private:
    fm::robot::SimRobot& sim_;
    SkinTracker& tracker_;
};

TEST(Recording, WithATrackerMeasuresThroughItOnceTheSkinHasSettled) {
    fm::robot::SimRobotConfig config;
    config.noise = 0.0;  // the sim's own measurement is not used
    fm::robot::SimRobot sim(config);
    SkinTracker tracker(sim, 0.1, 0.02);
    TrackedServos driver(sim, tracker);
    fm::robot::SafeRobot robot(driver);
    fm::robot::RecordingOptions options;
    options.actuators = {"jaw_open", "lip_corner_left"};
    options.intensities = {0.5, 1.0};
    options.samples = 4;
    const auto recording = fm::robot::recordExpressions(robot, options);
    ASSERT_EQ(recording.expressions.size(), 4);
    EXPECT_EQ(recording.tracker, "sim:skin");
    EXPECT_EQ(recording.face.vertexCount(), 302);
    EXPECT_EQ(recording.face.neutral.triangleCount(), sim.markerMesh().triangleCount());
    EXPECT_NEAR(recording.sampleStd, 0.02, 0.002);
    EXPECT_GT(recording.settleSeconds, 5 * 0.3);  // every pose waited for the skin
    const Positions neutral = sim.markersAt(Eigen::VectorXd::Zero(9));
    for (const fm::Expression& e : recording.expressions.expressions) {
        const Positions measured = e.positions - recording.expressions.neutral;
        const Positions exact = sim.markersAt(e.parameters) - neutral;
        EXPECT_GT(exact.cwiseAbs().maxCoeff(), 3.0);  // the poses move markers by millimetres
        EXPECT_LT((measured - exact).cwiseAbs().maxCoeff(), recording.noiseFloor)
            << "intensity " << e.intensity;
    }
    EXPECT_NE(recording.face.metadata.at("recorded").find("markers from marker tracker sim:skin"),
              std::string::npos);
    // Measuring as soon as the servos report still would be millimetres off.
    robot.connect();
    Eigen::VectorXd jaw = Eigen::VectorXd::Zero(9);
    jaw[6] = 20.0;
    robot.moveTo(jaw);
    const Positions early = tracker.measure().positions - sim.markersAt(jaw);
    EXPECT_GT(early.cwiseAbs().maxCoeff(), 1.0);
}

}  // namespace

namespace {

// A tracking program writing to a named pipe, stopping, and starting again.
TEST(PipeLineSource, ReadsAFifoAndGoesOnWhenTheWriterRestarts) {
    const std::filesystem::path fifo =
        std::filesystem::temp_directory_path() / ("facemap-markers-" + std::to_string(getpid()));
    std::filesystem::remove(fifo);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    fm::robot::StreamMarkerTracker tracker(fm::robot::makePipeLineSource(fifo.string()), 2.0);
    EXPECT_EQ(tracker.address(), "pipe:" + fifo.string());
    auto writeRun = [&](double first) {
        const int out = open(fifo.c_str(), O_WRONLY);  // blocks until the reader has it open
        std::string text = "markers a b\n";
        for (int i = 0; i < 3; ++i) {
            text += std::to_string(first + i) + " 1 2 3 4 5 " + std::to_string(i) + "\n";
        }
        (void)!write(out, text.data(), text.size());
        close(out);
    };
    std::thread writer([&] { writeRun(10.0); });
    tracker.connect();
    writer.join();
    EXPECT_EQ(tracker.markerNames(), (std::vector<std::string>{"a", "b"}));
    const MarkerFrame frame = tracker.measure();
    EXPECT_DOUBLE_EQ(frame.time, 12.0);  // the newest of the three
    EXPECT_DOUBLE_EQ(frame.positions(1, 2), 2.0);
    // The writer has gone: silence, not a closed connection.
    fm::robot::StreamMarkerTracker quick(fm::robot::makePipeLineSource(fifo.string()), 0.1);
    EXPECT_THROW((void)quick.connect(), fm::robot::TrackerTimeout);
    // Restarted, its clock starts again at 0 after the header: read on.
    std::thread again([&] { writeRun(0.0); });
    again.join();
    const MarkerFrame restarted = tracker.measure();
    EXPECT_DOUBLE_EQ(restarted.time, 2.0);
    EXPECT_EQ(tracker.connections(), 1);
    fm::robot::StreamMarkerTracker missing(fm::robot::makePipeLineSource("/no/such/fifo"), 0.1);
    try {
        missing.connect();
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(std::string(error.what()),
                  "marker tracker pipe:/no/such/fifo: cannot open: No such file or directory");
    }
    std::filesystem::remove(fifo);
}

}  // namespace
