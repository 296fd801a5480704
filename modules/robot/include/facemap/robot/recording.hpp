#pragma once
// Recording a robot face's expression set (thesis 5.1): for each chosen actuator and
// intensity, command the single-actuator pose, wait until it settles, measure the markers
// several times and average. The expressions are measured, never computed. A driver paired
// with an external marker tracker (RobotDriver::markerTracker) is measured through the
// tracker, and each pose waits until the tracked markers stop moving.

#include <string>
#include <vector>

#include "facemap/core/expression.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/robot/marker_tracker.hpp"
#include "facemap/robot/safe_robot.hpp"

namespace fm::robot {

// When tracked markers count as still: the mean of the newest `window` frames differs from
// the mean of `window` frames at least `span` seconds older (tracker time) by no more than
// the noise floor in every coordinate. The noise is estimated from the frames themselves
// (second differences, which a steady movement does not disturb).
struct MarkerSettleOptions {
    int window = 4;          // frames averaged at each end, >= 1
    double span = 0.25;      // seconds of tracker time between the two averages
    double timeout = 10.0;   // seconds (the driver's clock) before giving up
    double sigmas = 5.0;     // the floor in standard deviations of a difference of two means
    double tolerance = 0.0;  // and never below this (marker units): a noise-free tracker
};

struct MarkerSettleResult {
    int frames = 0;              // frames read while waiting
    double seconds = 0.0;        // on the driver's clock
    double noiseStd = 0.0;       // estimated std of one coordinate in one frame
    double largestChange = 0.0;  // of the last comparison
    double floor = 0.0;          // of the last comparison
};

// Reads frames until the markers are still. Throws fm::Error naming the tracker, the marker
// that still moved and by how much when they are not still within options.timeout.
[[nodiscard]] MarkerSettleResult waitForStillMarkers(MarkerTracker& tracker, Clock& clock,
                                                     const MarkerSettleOptions& options = {});

struct RecordingOptions {
    std::vector<std::string> actuators;  // names or globs; empty = every actuator
    // Fractions of the range on each side of neutral, as expression extraction (thesis 3.4).
    std::vector<double> intensities{0.25, 0.5, 0.75, 1.0};
    int samples = 5;  // measurements averaged per pose, >= 1
    // The noise floor is this many standard deviations of a displacement between two
    // averaged measurements (2D): displacements within it count as no movement.
    double noiseSigmas = 5.0;
    MarkerSettleOptions settle;  // with an external tracker only
};

struct RobotRecording {
    FaceModel face;             // kind Robot; neutral = the measured neutral markers
    ExpressionSet expressions;  // measured; measurementNoise = the noise floor
    double sampleStd = 0.0;     // pooled std of one marker coordinate in one measurement
    double noiseFloor = 0.0;
    int poses = 0;               // poses recorded, neutral included
    std::string tracker;         // the external tracker's address, empty without one
    double settleSeconds = 0.0;  // waited for still markers, all poses together
};

[[nodiscard]] RobotRecording recordExpressions(SafeRobot& robot, const RecordingOptions& options,
                                               const ProgressCallback& progress = {});

// The pose for one actuator at a fraction of its range (others neutral); what recording and
// playback command. Throws fm::Error when the fraction is outside [-1, 1].
[[nodiscard]] double actuatorValueAt(const Actuator& actuator, double fraction);

}  // namespace fm::robot
