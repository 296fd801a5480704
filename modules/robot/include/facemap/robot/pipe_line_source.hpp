#pragma once
// A named pipe (FIFO) or any readable file as a line source for the marker stream (POSIX, no
// Qt): `tracker.py > /tmp/markers.fifo`. A pipe has no connection to lose: when the writer
// stops, the stream is silent (a time-out); a restarted writer sends its header again.

#include <memory>
#include <string>

#include "facemap/robot/tracker_stream.hpp"

namespace fm::robot {

// "pipe:" + path as the address. Throws fm::Error at open() when the path cannot be opened.
[[nodiscard]] std::unique_ptr<LineSource> makePipeLineSource(const std::string& path);

}  // namespace fm::robot
