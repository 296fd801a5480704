#pragma once
// A marker tracker: whatever sees the face and reports where its markers are (a camera with
// an OpenCV script, a motion-capture system). A driver that moves actuators but senses no
// markers (a servo controller) is paired with one so its expressions can be recorded: the
// driver commands, the tracker measures.

#include <cstdint>
#include <string>
#include <vector>

#include "facemap/core/error.hpp"
#include "facemap/core/mesh.hpp"

namespace fm::robot {

struct MarkerFrame {
    double time = 0.0;       // seconds on the tracker's own clock
    Positions positions;     // one row per marker; NaN for a marker the tracker lost
    std::int64_t line = -1;  // where in the stream it came from, for messages; -1 unknown
};

// Thrown when the tracker sends nothing within its time-out. The message names its address.
class TrackerTimeout : public Error {
  public:
    using Error::Error;
};

class MarkerTracker {
  public:
    virtual ~MarkerTracker() = default;
    // Where the tracker is ("tcp://127.0.0.1:5555"), for every message about it.
    [[nodiscard]] virtual std::string address() const = 0;
    // Opens the stream and reads the marker names. Throws fm::Error with the reason.
    virtual void connect() = 0;
    virtual void disconnect() = 0;
    [[nodiscard]] virtual bool connected() const = 0;
    // Known once connected; the same on every reconnection (a change is an error).
    [[nodiscard]] virtual const std::vector<std::string>& markerNames() const = 0;
    [[nodiscard]] int markerCount() const { return static_cast<int>(markerNames().size()); }
    // Triangles between the markers, for display; empty when the tracker names none.
    [[nodiscard]] virtual std::vector<Triangle> triangles() const = 0;
    // The newest frame not returned before, waiting up to timeout() seconds for one; a
    // tracker that lost its connection is reconnected first. Throws TrackerTimeout when no
    // frame comes, fm::Error naming the line and field for a malformed stream.
    [[nodiscard]] virtual MarkerFrame measure() = 0;
    [[nodiscard]] virtual double timeout() const = 0;
    // One line for a user: "connected, 4 markers, 120 frames" or the last problem.
    [[nodiscard]] virtual std::string status() const = 0;
};

}  // namespace fm::robot
