// Recording a robot face: every expression is the average of measurements of the settled
// pose; the noise estimate and the noise floor, and that the mapping engine's noise threshold
// keeps still markers still despite the measurement noise.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "facemap/fec/region_problem.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/robot/recording.hpp"
#include "sim_robot.hpp"

namespace {

using fm::robot::RecordingOptions;
using fm::robot::SafeRobot;
using fm::robot::SimRobot;
using fm::robot::SimRobotConfig;

SimRobotConfig quiet() {
    SimRobotConfig config;
    config.noise = 0.0;
    return config;
}

TEST(SimRobot, HasAFewHundredMarkersOnItsParts) {
    SimRobot sim;
    const fm::Mesh mesh = sim.markerMesh();
    EXPECT_EQ(mesh.vertexCount(), 302);
    mesh.validate("sim-robot");
    EXPECT_EQ(sim.actuators().size(), 9u);
    const fm::RegionSet regions = sim.regions();
    EXPECT_EQ(regions.find("mouth")->vertices.size(), 46u);
    EXPECT_EQ(regions.find("jaw")->vertices.size(), 28u);
    EXPECT_EQ(regions.find("left_eyebrow")->vertices.size(), 14u);
    EXPECT_EQ(regions.find("left_eye")->vertices.size(), 20u);
    // The subject's left is +X: the left brow plate sits on the viewer's right.
    for (int v : regions.find("left_eyebrow")->vertices) {
        EXPECT_GT(mesh.vertices(v, 0), 0.0);
    }
}

TEST(SimRobot, ShippedRegionsFileMatchesTheParts) {
    const auto shipped = fm::io::loadRegions(std::filesystem::path(FACEMAP_RESOURCES) / "faces" /
                                             "sim-robot" / "sim-robot.regions.json");
    const fm::RegionSet parts = SimRobot().regions();
    ASSERT_EQ(shipped.regions.size(), parts.regions.size());
    EXPECT_EQ(shipped.vertexCount, 302);
    for (const fm::Region& region : parts.regions) {
        ASSERT_NE(shipped.find(region.name), nullptr) << region.name;
        EXPECT_EQ(shipped.find(region.name)->vertices, region.vertices) << region.name;
    }
}

TEST(SimRobot, PartsMoveAsTheirServosSay) {
    SimRobot sim(quiet());
    Eigen::VectorXd values = Eigen::VectorXd::Zero(9);
    const fm::Positions neutral = sim.markersAt(values);
    const fm::RegionSet regions = sim.regions();
    values[0] = 5.0;  // brow_raise_left: the plate rises 5 mm, nothing else moves
    const fm::Positions raised = sim.markersAt(values);
    for (int v = 0; v < neutral.rows(); ++v) {
        const bool onBrow = regions.find("left_eyebrow")->vertices.end() !=
                            std::find(regions.find("left_eyebrow")->vertices.begin(),
                                      regions.find("left_eyebrow")->vertices.end(), v);
        EXPECT_NEAR(raised(v, 1) - neutral(v, 1), onBrow ? 5.0 : 0.0, 1e-12) << v;
        EXPECT_NEAR(raised(v, 0), neutral(v, 0), 1e-12);
    }
    values.setZero();
    values[6] = 10.0;  // jaw_open: the chin swings down and back, the forehead stays
    const fm::Positions open = sim.markersAt(values);
    for (int v : regions.find("jaw")->vertices) {
        EXPECT_LT(open(v, 1), neutral(v, 1) - 5.0);
        EXPECT_LT(open(v, 2), neutral(v, 2));
    }
    EXPECT_NEAR((open.row(0) - neutral.row(0)).norm(), 0.0, 1e-12);
}

TEST(Recording, ExpressionsAreTheSettledPosesAsMeasured) {
    SimRobot sim(quiet());
    SafeRobot robot(sim);
    RecordingOptions options;
    options.samples = 3;
    const auto recording = fm::robot::recordExpressions(robot, options);
    const fm::ExpressionSet& set = recording.expressions;
    EXPECT_EQ(set.size(), 9 * 4);  // every actuator has a positive side
    EXPECT_EQ(recording.poses, 1 + 36);
    EXPECT_EQ(set.parameterNames.front(), "brow_raise_left");
    EXPECT_EQ(recording.face.kind, fm::FaceKind::Robot);
    EXPECT_EQ(recording.face.vertexCount(), 302);
    for (const fm::Expression& e : set.expressions) {
        // Noise-free, settled: exactly the pose's markers, and the intensity is the value.
        EXPECT_LT((e.positions - sim.markersAt(e.parameters)).cwiseAbs().maxCoeff(), 1e-9)
            << set.label(static_cast<int>(&e - set.expressions.data()));
        EXPECT_DOUBLE_EQ(e.parameters[e.parameter], e.intensity);
    }
    EXPECT_EQ(set.label(27), "jaw_open@20");  // 4th intensity of the 7th actuator: the limit
    EXPECT_LT(recording.sampleStd, 1e-12);    // identical measurements, up to rounding
    EXPECT_LT(set.measurementNoise, 1e-12);
    // The face goes back to neutral after recording.
    EXPECT_LT(sim.servoPositions().cwiseAbs().maxCoeff(), 1e-12);
    // The display deformer reproduces the measurements at the recorded values.
    const fm::Expression& jaw = set.expressions[26];
    EXPECT_LT((recording.face.deform(jaw.parameters) - jaw.positions).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Recording, NegativeIntensitiesOnlyWhereTheRangeHasThem) {
    SimRobot sim(quiet());
    SafeRobot robot(sim);
    RecordingOptions options;
    options.samples = 1;
    options.intensities = {-1.0, 1.0};
    options.actuators = {"jaw_open", "lip_corner_*"};
    const auto recording = fm::robot::recordExpressions(robot, options);
    // jaw_open has nothing below neutral; each lip corner has both sides.
    ASSERT_EQ(recording.expressions.size(), 5);
    EXPECT_EQ(recording.expressions.label(0), "jaw_open@20");
    EXPECT_EQ(recording.expressions.label(1), "lip_corner_left@-25");
}

TEST(Recording, AveragesNoisyMeasurementsAndEstimatesTheirNoise) {
    SimRobotConfig config;
    config.noise = 0.05;
    config.seed = 7;
    SimRobot sim(config);
    SafeRobot robot(sim);
    RecordingOptions options;
    options.samples = 8;
    options.actuators = {"jaw_open", "brow_raise_left"};
    const auto recording = fm::robot::recordExpressions(robot, options);
    // 9 poses x 7 degrees of freedom x 906 coordinates: the estimate is within a few percent.
    EXPECT_NEAR(recording.sampleStd, 0.05, 0.0025);
    EXPECT_NEAR(recording.noiseFloor, 5.0 * recording.sampleStd * std::sqrt(2.0 / 8.0), 1e-15);
    EXPECT_DOUBLE_EQ(recording.expressions.measurementNoise, recording.noiseFloor);
    // An average of 8 is closer to the truth than one measurement: std 0.05 / sqrt(8).
    for (const fm::Expression& e : recording.expressions.expressions) {
        const fm::Positions error = e.positions - sim.markersAt(e.parameters);
        const double rms = std::sqrt(error.squaredNorm() / static_cast<double>(error.size()));
        EXPECT_NEAR(rms, 0.05 / std::sqrt(8.0), 0.003);
    }
    // Measured, not computed: another seed gives other positions.
    SimRobotConfig other = config;
    other.seed = 8;
    SimRobot sim2(other);
    SafeRobot robot2(sim2);
    const auto again = fm::robot::recordExpressions(robot2, options);
    EXPECT_GT((again.expressions.expressions[0].positions -
               recording.expressions.expressions[0].positions)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-3);
}

// The upper lip's two centre markers are on no lever and no hinge: they never move. With
// measurement noise their displacements are not zero; the noise floor keeps them inactive,
// and without it the mapping engine would take them for moving vertices.
TEST(Recording, NoiseFloorKeepsStillMarkersInactiveInTheMappingEngine) {
    SimRobotConfig config;
    config.noise = 0.05;
    SimRobot sim(config);
    SafeRobot robot(sim);
    RecordingOptions options;
    options.samples = 4;
    auto recording = fm::robot::recordExpressions(robot, options);
    const fm::RegionSet regions = sim.regions();
    const fm::Region& mouth = *regions.find("mouth");

    // Truth: which mouth markers move more than 0.01 mm in some single-actuator pose.
    std::vector<int> moving;
    const fm::Positions neutral = sim.markersAt(Eigen::VectorXd::Zero(9));
    for (int v : mouth.vertices) {
        for (const fm::Expression& e : recording.expressions.expressions) {
            const fm::Positions exact = sim.markersAt(e.parameters);
            if (std::hypot(exact(v, 0) - neutral(v, 0), exact(v, 1) - neutral(v, 1)) > 0.01) {
                moving.push_back(v);
                break;
            }
        }
    }
    ASSERT_EQ(moving.size(), mouth.vertices.size() - 2);

    const fm::fec::RegionProblem withFloor(recording.expressions, mouth, recording.expressions,
                                           mouth);
    std::vector<int> active = withFloor.source().activeVertices;
    std::sort(active.begin(), active.end());
    EXPECT_EQ(active, moving);
    EXPECT_GE(withFloor.source().noiseThreshold, recording.noiseFloor);

    recording.expressions.measurementNoise = 0.0;  // as if the set did not say it was measured
    const fm::fec::RegionProblem withoutFloor(recording.expressions, mouth, recording.expressions,
                                              mouth);
    EXPECT_EQ(withoutFloor.source().activeVertices.size(), mouth.vertices.size());
}

}  // namespace
