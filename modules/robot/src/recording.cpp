#include "facemap/robot/recording.hpp"

#include <cmath>

#include "facemap/robot/measured_deformer.hpp"

namespace fm::robot {
namespace {

struct AveragedPose {
    Positions mean;
    double squaredDeviations = 0.0;  // sum over samples and coordinates
    Eigen::Index degreesOfFreedom = 0;
};

AveragedPose measureAveraged(SafeRobot& robot, int samples, int vertexCount) {
    std::vector<Positions> taken;
    for (int s = 0; s < samples; ++s) {
        Positions markers = robot.measure();
        if (markers.rows() != vertexCount) {
            throw Error("robot '" + robot.driver().name() + "' measured " +
                        std::to_string(markers.rows()) + " markers, its layout has " +
                        std::to_string(vertexCount));
        }
        if (!markers.allFinite()) {
            throw Error("robot '" + robot.driver().name() +
                        "' measured a marker position that is not a number (lost marker?)");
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

}  // namespace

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
    const Mesh layout = driver.markerMesh();
    const int vertexCount = layout.vertexCount();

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
    const Eigen::VectorXd neutralPose = robot.neutral();
    double squared = 0.0;
    Eigen::Index freedom = 0;
    auto record = [&](const Eigen::VectorXd& pose) {
        robot.moveTo(pose);
        AveragedPose measured = measureAveraged(robot, options.samples, vertexCount);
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
    set.validate(face.name);
    return recording;
}

}  // namespace fm::robot
