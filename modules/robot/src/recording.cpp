#include "facemap/robot/recording.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "facemap/robot/measured_deformer.hpp"

namespace fm::robot {
namespace {

struct AveragedPose {
    Positions mean;
    double squaredDeviations = 0.0;  // sum over samples and coordinates
    Eigen::Index degreesOfFreedom = 0;
};

// `measureOnce` gives one measurement and what to call it in messages.
template <typename Measure>
AveragedPose measureAveraged(const std::string& who, Measure measureOnce, int samples,
                             int vertexCount) {
    std::vector<Positions> taken;
    for (int s = 0; s < samples; ++s) {
        Positions markers = measureOnce();
        if (markers.rows() != vertexCount) {
            throw Error(who + " measured " + std::to_string(markers.rows()) +
                        " markers, its layout has " + std::to_string(vertexCount));
        }
        if (!markers.allFinite()) {
            throw Error(who + " measured a marker position that is not a number (lost marker?)");
        }
        taken.push_back(std::move(markers));
    }
    AveragedPose pose;
    pose.mean = Positions::Zero(vertexCount, 3);
    for (const Positions& markers : taken) {
        pose.mean += markers;
    }
    pose.mean /= static_cast<double>(samples);
    for (const Positions& markers : taken) {
        pose.squaredDeviations += (markers - pose.mean).squaredNorm();
    }
    pose.degreesOfFreedom = static_cast<Eigen::Index>(samples - 1) * vertexCount * 3;
    return pose;
}

// Three significant digits: enough for a user reading a message.
std::string shortNumber(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
}

std::string trackerName(const MarkerTracker& tracker) {
    return "marker tracker " + tracker.address();
}

// A frame with every marker, or an error naming the one the tracker lost.
Positions trackedMarkers(MarkerTracker& tracker) {
    MarkerFrame frame = tracker.measure();
    const std::vector<std::string>& names = tracker.markerNames();
    for (Eigen::Index v = 0; v < frame.positions.rows(); ++v) {
        if (!frame.positions.row(v).allFinite()) {
            const std::string name = static_cast<std::size_t>(v) < names.size()
                                         ? names[static_cast<std::size_t>(v)]
                                         : std::to_string(v);
            throw Error::atLine(trackerName(tracker), frame.line,
                                "lost marker '" + name + "' while measuring a settled pose");
        }
    }
    return std::move(frame.positions);
}

Positions meanOf(const std::deque<MarkerFrame>& frames, std::size_t first, std::size_t count) {
    Positions mean = Positions::Zero(frames[first].positions.rows(), 3);
    for (std::size_t i = first; i < first + count; ++i) {
        mean += frames[i].positions;
    }
    return mean / static_cast<double>(count);
}

}  // namespace

MarkerSettleResult waitForStillMarkers(MarkerTracker& tracker, Clock& clock,
                                       const MarkerSettleOptions& options) {
    if (options.window < 1 || !(options.span >= 0.0) || !(options.timeout > 0.0) ||
        !(options.sigmas >= 0.0) || !(options.tolerance >= 0.0)) {
        throw Error::atField("robot recording", "settle",
                             "needs window >= 1, span >= 0, timeout > 0, sigmas and "
                             "tolerance >= 0");
    }
    const auto window = static_cast<std::size_t>(options.window);
    const double start = clock.now();
    const std::vector<std::string>& names = tracker.markerNames();
    std::deque<MarkerFrame> frames;
    MarkerSettleResult result;
    int lostFrames = 0;
    Eigen::Index movingMarker = -1;
    while (true) {
        MarkerFrame frame = tracker.measure();
        ++result.frames;
        if (frame.positions.rows() != tracker.markerCount()) {
            throw Error::atLine(trackerName(tracker), frame.line,
                                "a frame has " + std::to_string(frame.positions.rows()) +
                                    " markers, the header named " +
                                    std::to_string(tracker.markerCount()));
        }
        if (frame.positions.allFinite()) {
            frames.push_back(std::move(frame));
        } else {
            ++lostFrames;  // an occluded marker while moving: wait for a whole frame
        }
        // Keep one frame at least `span` older than the newest, and the ones after it.
        const double newest = frames.empty() ? 0.0 : frames.back().time;
        while (frames.size() > 2 * window && frames[1].time <= newest - options.span) {
            frames.pop_front();
        }
        if (frames.size() >= 2 * window && frames.front().time <= newest - options.span) {
            // Noise from second differences: a steady movement cancels, noise adds up 6x.
            double squared = 0.0;
            Eigen::Index terms = 0;
            for (std::size_t i = 1; i + 1 < frames.size(); ++i) {
                squared +=
                    (frames[i + 1].positions - 2.0 * frames[i].positions + frames[i - 1].positions)
                        .squaredNorm();
                terms += frames[i].positions.size();
            }
            result.noiseStd =
                terms > 0 ? std::sqrt(squared / (6.0 * static_cast<double>(terms))) : 0.0;
            result.floor = std::max(options.tolerance, options.sigmas * result.noiseStd *
                                                           std::sqrt(2.0 / options.window));
            const Positions change =
                (meanOf(frames, frames.size() - window, window) - meanOf(frames, 0, window))
                    .cwiseAbs();
            Eigen::Index column = 0;
            result.largestChange = change.maxCoeff(&movingMarker, &column);
            if (result.largestChange <= result.floor) {
                result.seconds = clock.now() - start;
                return result;
            }
        }
        if (clock.now() - start > options.timeout) {
            std::string why;
            if (movingMarker >= 0) {
                const std::string name = static_cast<std::size_t>(movingMarker) < names.size()
                                             ? names[static_cast<std::size_t>(movingMarker)]
                                             : std::to_string(movingMarker);
                why = ": marker '" + name + "' still moved " + shortNumber(result.largestChange) +
                      " in " + shortNumber(frames.back().time - frames.front().time) +
                      " s of tracker time, above the noise floor " + shortNumber(result.floor);
            } else {
                why = ": not enough frames " + shortNumber(options.span) +
                      " s of tracker time apart (does the frame time advance?)";
            }
            if (lostFrames > 0) {
                why += "; " + std::to_string(lostFrames) + " frames had lost markers";
            }
            throw Error::inFile(trackerName(tracker), "the markers did not stop moving within " +
                                                          shortNumber(options.timeout) + " s" +
                                                          why);
        }
    }
}

double actuatorValueAt(const Actuator& actuator, double fraction) {
    if (!std::isfinite(fraction) || std::abs(fraction) > 1.0) {
        throw Error("intensity " + std::to_string(fraction) + " of actuator '" + actuator.name +
                    "' must be a fraction in [-1, 1] of its range");
    }
    const double span =
        fraction >= 0 ? actuator.maximum - actuator.neutral : actuator.neutral - actuator.minimum;
    return actuator.neutral + fraction * span;
}

RobotRecording recordExpressions(SafeRobot& robot, const RecordingOptions& options,
                                 const ProgressCallback& progress) {
    if (options.samples < 1) {
        throw Error::atField("robot recording", "samples", "needs at least one measurement");
    }
    for (double fraction : options.intensities) {
        if (!std::isfinite(fraction) || fraction == 0.0 || std::abs(fraction) > 1.0) {
            throw Error::atField("robot recording", "intensities",
                                 "intensity " + std::to_string(fraction) +
                                     " must be a non-zero fraction in [-1, 1] of the range");
        }
    }
    RobotDriver& driver = robot.driver();
    const std::vector<Actuator>& actuators = robot.actuators();
    MarkerTracker* const tracker = driver.markerTracker();
    Mesh layout;
    if (tracker == nullptr) {
        layout = driver.markerMesh();
    }

    RobotRecording recording;
    FaceModel& face = recording.face;
    face.name = driver.name();
    face.title = driver.name() + " (recorded)";
    face.kind = FaceKind::Robot;
    face.sourcePath = "robot:" + driver.name();
    for (const Actuator& a : actuators) {
        Parameter parameter;
        parameter.name = a.name;
        parameter.minimum = a.minimum;
        parameter.maximum = a.maximum;
        parameter.neutral = a.neutral;
        parameter.group = "actuator";
        parameter.description = "actuator in " + (a.unit.empty() ? "device units" : a.unit) +
                                ", at most " + std::to_string(a.maxSpeed) + " per second";
        face.parameters.push_back(std::move(parameter));
    }
    // Which actuators: the same selection rules as extraction, on the actuators' names.
    const std::vector<int> chosen = selectParameters(face, options.actuators);

    robot.connect();
    if (tracker != nullptr) {
        // The markers are the tracker's: their names from its header, their triangles if any.
        if (!tracker->connected()) {
            tracker->connect();
        }
        layout.vertices = Positions::Zero(tracker->markerCount(), 3);
        layout.triangles = tracker->triangles();
        recording.tracker = tracker->address();
    }
    const int vertexCount = layout.vertexCount();
    const Eigen::VectorXd neutralPose = robot.neutral();
    const std::string who = "robot '" + driver.name() + "'";
    double squared = 0.0;
    Eigen::Index freedom = 0;
    auto measureTracked = [&](const Eigen::VectorXd& pose) {
        robot.moveTo(pose);
        recording.settleSeconds +=
            waitForStillMarkers(*tracker, robot.clock(), options.settle).seconds;
        return measureAveraged(
            trackerName(*tracker), [&] { return trackedMarkers(*tracker); }, options.samples,
            vertexCount);
    };
    auto record = [&](const Eigen::VectorXd& pose) {
        AveragedPose measured;
        if (tracker == nullptr) {
            robot.moveTo(pose);
            measured = measureAveraged(
                who, [&] { return robot.measure(); }, options.samples, vertexCount);
        } else {
            try {
                measured = measureTracked(pose);
            } catch (const Error&) {
                // The tracker failed, not the robot: leave the face at neutral, then report.
                try {
                    robot.moveTo(neutralPose);
                } catch (const Error&) {
                }
                throw;
            }
        }
        squared += measured.squaredDeviations;
        freedom += measured.degreesOfFreedom;
        ++recording.poses;
        return measured.mean;
    };

    ExpressionSet& set = recording.expressions;
    set.faceName = face.name;
    for (const Actuator& a : actuators) {
        set.parameterNames.push_back(a.name);
    }
    set.neutral = record(neutralPose);
    const double total = static_cast<double>(chosen.size() * options.intensities.size());
    int done = 0;
    for (int k : chosen) {
        const Actuator& actuator = actuators[static_cast<std::size_t>(k)];
        for (double fraction : options.intensities) {
            ++done;
            const double span = fraction > 0 ? actuator.maximum - actuator.neutral
                                             : actuator.neutral - actuator.minimum;
            if (span <= 0.0) {
                continue;  // no range on that side: no expression, as in extraction
            }
            Expression expression;
            expression.parameters = neutralPose;
            expression.parameter = k;
            expression.intensity = actuatorValueAt(actuator, fraction);
            expression.parameters[k] = expression.intensity;
            expression.positions = record(expression.parameters);
            set.expressions.push_back(std::move(expression));
            if (!reportProgress(progress, done / total, actuator.name)) {
                robot.moveTo(neutralPose);
                throw Cancelled{};
            }
        }
    }
    robot.moveTo(neutralPose);

    recording.sampleStd = freedom > 0 ? std::sqrt(squared / static_cast<double>(freedom)) : 0.0;
    // A displacement is the difference of two means of `samples` measurements: per axis its
    // noise has std sampleStd * sqrt(2 / samples).
    recording.noiseFloor =
        options.noiseSigmas * recording.sampleStd * std::sqrt(2.0 / options.samples);
    set.measurementNoise = recording.noiseFloor;

    face.neutral.vertices = set.neutral;
    face.neutral.triangles = layout.triangles;
    for (int k : chosen) {
        std::vector<MeasuredActuatorDeformer::Sample> samples;
        for (const Expression& e : set.expressions) {
            if (e.parameter == k) {
                samples.push_back({e.intensity, e.positions - set.neutral});
            }
        }
        if (!samples.empty()) {
            face.deformers.push_back(
                std::make_unique<MeasuredActuatorDeformer>(k, neutralPose[k], std::move(samples)));
        }
    }
    face.metadata["recorded"] = "measured through driver '" + driver.name() + "'";
    face.metadata["samples per pose"] = std::to_string(options.samples);
    face.metadata["measurement std"] = std::to_string(recording.sampleStd);
    face.metadata["noise floor"] = std::to_string(recording.noiseFloor);
    if (tracker != nullptr) {
        std::string names;
        for (const std::string& name : tracker->markerNames()) {
            names += (names.empty() ? "" : " ") + name;
        }
        face.metadata["recorded"] += ", markers from " + trackerName(*tracker);
        face.metadata["markers"] = names;
    }
    set.validate(face.name);
    return recording;
}

}  // namespace fm::robot
