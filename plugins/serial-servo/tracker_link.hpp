#pragma once
// The marker stream (facemap/robot/tracker_stream.hpp) over Qt devices: a TCP connection to
// the tracking program (QTcpSocket) or a serial port it writes to (QSerialPort), both used
// without an event loop through their blocking waitFor* calls; or a named pipe (POSIX,
// facemap/robot/pipe_line_source.hpp).

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "facemap/robot/tracker_stream.hpp"

namespace fm::robot {

struct TrackerLinkConfig {
    enum class Kind { Tcp, Serial, Pipe };
    Kind kind = Kind::Tcp;
    std::string host;    // tcp
    int port = 0;        // tcp
    std::string device;  // serial: "/dev/ttyUSB0"; pipe: the FIFO's path
    int baud = 115200;   // serial
    int timeoutMs = 1000;
    // "tcp://host:port", "serial:/dev/ttyUSB0" or "pipe:/tmp/markers.fifo"
    [[nodiscard]] std::string address() const;
};

// The `tracker` setting: "tcp://HOST:PORT", "HOST:PORT", "serial:/dev/ttyUSB0",
// "pipe:/tmp/markers.fifo" (a named pipe the tracking program writes to), or
// {"address": ..., "timeout_ms": 1000, "baud": 115200}. Throws fm::Error naming `field`.
[[nodiscard]] TrackerLinkConfig trackerLinkFromJson(const nlohmann::json& setting,
                                                    const std::string& origin,
                                                    const std::string& field);

[[nodiscard]] std::unique_ptr<LineSource> makeTrackerLink(const TrackerLinkConfig& config);

// A tracker ready to connect: the stream read from the link.
[[nodiscard]] std::unique_ptr<StreamMarkerTracker> makeStreamTracker(
    const TrackerLinkConfig& config);

}  // namespace fm::robot
