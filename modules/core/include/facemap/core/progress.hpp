#pragma once
// Long work reports progress through a callback and can be cancelled by it (MeshLab style):
// compute code never touches a GUI.

#include <functional>
#include <string_view>

namespace fm {

// fraction in [0, 1]; returns false to ask the work to stop as soon as it can.
using ProgressCallback = std::function<bool(double fraction, std::string_view message)>;

// Thrown by work that was asked to stop through its ProgressCallback.
struct Cancelled {};

inline bool reportProgress(const ProgressCallback& progress, double fraction,
                           std::string_view message) {
    return !progress || progress(fraction, message);
}

}  // namespace fm
