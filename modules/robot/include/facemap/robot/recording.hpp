#pragma once
// Recording a robot face's expression set (thesis 5.1): for each chosen actuator and
// intensity, command the single-actuator pose, wait until it settles, measure the markers
// several times and average. The expressions are measured, never computed.

#include <string>
#include <vector>

#include "facemap/core/expression.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/robot/safe_robot.hpp"

namespace fm::robot {

struct RecordingOptions {
    std::vector<std::string> actuators;  // names or globs; empty = every actuator
    // Fractions of the range on each side of neutral, as expression extraction (thesis 3.4).
    std::vector<double> intensities{0.25, 0.5, 0.75, 1.0};
    int samples = 5;  // measurements averaged per pose, >= 1
    // The noise floor is this many standard deviations of a displacement between two
    // averaged measurements (2D): displacements within it count as no movement.
    double noiseSigmas = 5.0;
};

struct RobotRecording {
    FaceModel face;             // kind Robot; neutral = the measured neutral markers
    ExpressionSet expressions;  // measured; measurementNoise = the noise floor
    double sampleStd = 0.0;     // pooled std of one marker coordinate in one measurement
    double noiseFloor = 0.0;
    int poses = 0;  // poses recorded, neutral included
};

[[nodiscard]] RobotRecording recordExpressions(SafeRobot& robot, const RecordingOptions& options,
                                               const ProgressCallback& progress = {});

// The pose for one actuator at a fraction of its range (others neutral); what recording and
// playback command. Throws fm::Error when the fraction is outside [-1, 1].
[[nodiscard]] double actuatorValueAt(const Actuator& actuator, double fraction);

}  // namespace fm::robot
