#pragma once
// The marker stream: a line protocol an external tracking program (an OpenCV or motion-capture
// script) sends over TCP, a serial port or a pipe, and a MarkerTracker that reads it from any
// line source. The transports that need Qt (QTcpSocket, QSerialPort) live in plugins; this
// file has none.
//
// Protocol "facemap marker stream", text, one record per line ('\n', a '\r' before it is
// ignored), fields separated by spaces or tabs:
//
//   # anything                      a comment; blank lines are ignored too
//   markers NAME1 NAME2 ... NAMEn   the header: the markers' names, once, before any frame
//   triangles A B C [A B C ...]     optional, after the header: 0-based marker indices
//   T X1 Y1 Z1 ... Xn Yn Zn         one frame: T in seconds on the tracker's clock (never
//                                   decreasing), then x y z of every marker in header order;
//                                   "nan nan nan" for a marker the tracker lost
//
// Coordinates are in the tracker's unit (millimetres recommended) in the face frame: +Y up,
// +Z towards the camera, +X towards the viewer's right. A tracker that reconnects or restarts
// sends the header again (its clock may start again there); the names must not change.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "facemap/robot/marker_tracker.hpp"

namespace fm::robot {

// Parses the protocol line by line. Errors name the origin, the line number and the field
// (1-based, whitespace-separated).
class MarkerStreamParser {
  public:
    explicit MarkerStreamParser(std::string origin);

    // One line without its '\n'. A frame line gives a frame; header and comment lines none.
    [[nodiscard]] std::optional<MarkerFrame> parseLine(std::string_view line);
    // A new connection: line numbers start again at 1 and the header comes again.
    void restart();

    [[nodiscard]] bool hasHeader() const { return hasHeader_; }
    [[nodiscard]] const std::vector<std::string>& markerNames() const { return names_; }
    [[nodiscard]] const std::vector<Triangle>& triangles() const { return triangles_; }
    [[nodiscard]] std::int64_t lineNumber() const { return line_; }
    [[nodiscard]] const std::string& origin() const { return origin_; }

  private:
    [[nodiscard]] Error errorAt(int field, const std::string& message) const;

    std::string origin_;
    std::int64_t line_ = 0;
    bool hasHeader_ = false;
    std::vector<std::string> names_;
    std::vector<Triangle> triangles_;
    std::optional<double> lastTime_;
};

// What a tracking program writes (its simulators use these).
[[nodiscard]] std::string formatMarkerHeader(const std::vector<std::string>& names);
[[nodiscard]] std::string formatMarkerFrame(double time, const Positions& positions);

// A byte stream read as lines: a TCP connection, a serial port, a pipe.
class LineSource {
  public:
    virtual ~LineSource() = default;
    [[nodiscard]] virtual std::string address() const = 0;
    // Throws fm::Error naming the address and the reason (refused, no such port).
    virtual void open(double timeoutSeconds) = 0;
    virtual void close() = 0;
    // False once the other side has closed the connection.
    [[nodiscard]] virtual bool isOpen() const = 0;
    // The next complete line without its '\n', waiting up to timeoutSeconds (0: only what has
    // arrived); nothing when no line came in time or the connection closed.
    [[nodiscard]] virtual std::optional<std::string> readLine(double timeoutSeconds) = 0;
};

// A MarkerTracker reading the protocol above from a line source.
class StreamMarkerTracker final : public MarkerTracker {
  public:
    StreamMarkerTracker(std::unique_ptr<LineSource> source, double timeoutSeconds);
    ~StreamMarkerTracker() override;

    [[nodiscard]] std::string address() const override { return address_; }
    void connect() override;
    void disconnect() override;
    [[nodiscard]] bool connected() const override;
    [[nodiscard]] const std::vector<std::string>& markerNames() const override { return names_; }
    [[nodiscard]] std::vector<Triangle> triangles() const override { return triangles_; }
    [[nodiscard]] MarkerFrame measure() override;
    [[nodiscard]] double timeout() const override { return timeout_; }
    [[nodiscard]] std::string status() const override;

    [[nodiscard]] int connections() const { return connections_; }  // opened so far

  private:
    using Steady = std::chrono::steady_clock;
    [[nodiscard]] double secondsLeft(Steady::time_point deadline) const;
    [[nodiscard]] std::optional<MarkerFrame> parse(const std::string& line);
    [[nodiscard]] std::string milliseconds() const;

    std::unique_ptr<LineSource> source_;
    std::string address_;
    double timeout_;
    MarkerStreamParser parser_;
    std::vector<std::string> names_;
    std::vector<Triangle> triangles_;
    bool open_ = false;
    int connections_ = 0;
    std::int64_t frames_ = 0;
    std::int64_t lastFrameLine_ = -1;
    std::string lastProblem_;
};

}  // namespace fm::robot
