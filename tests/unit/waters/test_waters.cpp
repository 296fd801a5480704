// Waters' muscle face: the .dat reader (mirror, weld, muscles, macros, jaw), the two muscle
// variants against hand-computed displacements, bad files, and the shipped region labels.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/io/files.hpp"
#include "facemap/io/waters.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kFaceFolder = fs::path(FACEMAP_RESOURCES) / "faces" / "waters";
constexpr int kHalfVertices = 256;  // faceline.dat's count
constexpr double kPi = std::numbers::pi;

const fm::io::WatersFace& shippedFace() {
    static const fm::io::WatersFace face = fm::io::readWatersFace(kFaceFolder);
    return face;
}

Eigen::Vector3d vertex(const fm::FaceModel& model, int id) {
    return model.neutral.vertices.row(id).transpose();
}

Eigen::VectorXd valuesWith(const fm::FaceModel& model, const std::string& name, double value) {
    Eigen::VectorXd values = model.neutralValues();
    const int index = model.parameterIndex(name);
    EXPECT_GE(index, 0) << name;
    values[index] = value;
    return values;
}

const fm::WatersMuscleDeformer& muscleDeformer(const fm::FaceModel& model,
                                               const std::string& name) {
    const int index = model.parameterIndex(name);
    for (const auto& deformer : model.deformers) {
        const auto* muscle = dynamic_cast<const fm::WatersMuscleDeformer*>(deformer.get());
        if (muscle != nullptr && muscle->parameters().front() == index) {
            return *muscle;
        }
    }
    throw std::runtime_error("no muscle " + name);
}

// ---------------------------------------------------------------------------------------
// The shipped face

TEST(WatersFace, CountsMatchTheIssue) {
    const fm::FaceModel& model = shippedFace().model;
    EXPECT_EQ(model.vertexCount(), 478);
    EXPECT_EQ(model.neutral.triangleCount(), 876);
    EXPECT_EQ(model.parameterCount(), 19);
    EXPECT_EQ(model.kind, fm::FaceKind::Muscle);
    int muscles = 0;
    for (const fm::Parameter& parameter : model.parameters) {
        EXPECT_EQ(parameter.minimum, 0.0) << parameter.name;
        EXPECT_EQ(parameter.maximum, 1.0) << parameter.name;
        muscles += parameter.group == "muscle" ? 1 : 0;
    }
    EXPECT_EQ(muscles, 18);
    EXPECT_EQ(model.parameters.back().name, "jaw_rotation");
    EXPECT_EQ(model.parameters.back().group, "jaw");
    EXPECT_EQ(model.parameters.front().name, "Left_Zygomatic_Major");
    EXPECT_EQ(model.metadata.at("index.ignored-lines"), "1");
    EXPECT_EQ(model.metadata.at("muscle-variant"), "SimpleFace");
}

TEST(WatersFace, FileVerticesKeepTheirIdsAndMirrorsAreSymmetric) {
    const fm::io::WatersFace& face = shippedFace();
    const fm::FaceModel& model = face.model;
    // faceline.dat's second row (file id 2) is vertex 1.
    EXPECT_TRUE(vertex(model, 1).isApprox(Eigen::Vector3d(0.0, -2.456, 8.98)));
    ASSERT_EQ(std::ssize(face.mirrorOf), model.vertexCount());
    for (int v = 0; v < model.vertexCount(); ++v) {
        const int image = face.mirrorOf[static_cast<std::size_t>(v)];
        EXPECT_EQ(face.mirrorOf[static_cast<std::size_t>(image)], v);
        const Eigen::Vector3d p = vertex(model, v);
        const Eigen::Vector3d q = vertex(model, image);
        EXPECT_EQ(q.x(), -p.x()) << v;
        EXPECT_EQ(q.y(), p.y()) << v;
        EXPECT_EQ(q.z(), p.z()) << v;
        EXPECT_EQ(image == v, p.x() == 0.0) << v;
        // The file's half is x <= 0; the images are appended after it.
        if (v < kHalfVertices) {
            EXPECT_LE(p.x(), 0.0);
        } else {
            EXPECT_GT(p.x(), 0.0);
        }
    }
    // The triangle set is mirror-symmetric: each triangle's image is a triangle.
    std::set<std::array<int, 3>> triangles;
    for (fm::Triangle t : model.neutral.triangles) {
        std::sort(t.begin(), t.end());
        triangles.insert(t);
    }
    EXPECT_EQ(std::ssize(triangles), 876);  // no triangle twice
    for (const fm::Triangle& t : model.neutral.triangles) {
        std::array<int, 3> image{};
        for (std::size_t c = 0; c < 3; ++c) {
            image[c] = face.mirrorOf[static_cast<std::size_t>(t[c])];
        }
        std::sort(image.begin(), image.end());
        EXPECT_TRUE(triangles.contains(image));
    }
}

TEST(WatersFace, MidlineIsWeldedWithoutDuplicates) {
    const fm::FaceModel& model = shippedFace().model;
    // No two vertices share a position (an unwelded midline would give 34 pairs).
    std::set<std::array<double, 3>> positions;
    int midline = 0;
    for (int v = 0; v < model.vertexCount(); ++v) {
        const Eigen::Vector3d p = vertex(model, v);
        EXPECT_TRUE(positions.insert({p.x(), p.y(), p.z()}).second) << "duplicate at " << v;
        midline += p.x() == 0.0 ? 1 : 0;
    }
    EXPECT_EQ(midline, 34);
    EXPECT_EQ(model.vertexCount(), 2 * kHalfVertices - midline);
    // Every edge along the midline joins the two halves: one triangle on each side.
    std::map<std::pair<int, int>, int> uses;
    for (const fm::Triangle& t : model.neutral.triangles) {
        for (int c = 0; c < 3; ++c) {
            const int a = t[static_cast<std::size_t>(c)];
            const int b = t[static_cast<std::size_t>((c + 1) % 3)];
            ++uses[{std::min(a, b), std::max(a, b)}];
        }
    }
    int midlineEdges = 0;
    for (const auto& [edge, count] : uses) {
        if (model.neutral.vertices(edge.first, 0) == 0.0 &&
            model.neutral.vertices(edge.second, 0) == 0.0) {
            ++midlineEdges;
            EXPECT_EQ(count, 2) << edge.first << "-" << edge.second;
        }
    }
    EXPECT_GT(midlineEdges, 20);
    // Mirrored triangles have their winding reversed: no directed edge is used twice, so
    // the two halves (and the welded seam) face the same way.
    std::set<std::pair<int, int>> directed;
    for (const fm::Triangle& t : model.neutral.triangles) {
        for (int c = 0; c < 3; ++c) {
            const std::pair<int, int> edge{t[static_cast<std::size_t>(c)],
                                           t[static_cast<std::size_t>((c + 1) % 3)]};
            EXPECT_TRUE(directed.insert(edge).second) << edge.first << "->" << edge.second;
        }
    }
}

TEST(WatersFace, MusclesComeInMirroredPairsAndNameTheSubjectsSide) {
    const fm::FaceModel& model = shippedFace().model;
    for (int p = 0; p < 18; p += 2) {
        const auto& left = muscleDeformer(model, model.parameters[p].name).shape();
        const auto& right = muscleDeformer(model, model.parameters[p + 1].name).shape();
        ASSERT_EQ(left.name.substr(0, 5), "Left_");
        EXPECT_EQ(right.name, "Right_" + left.name.substr(5));
        // The file's Left_ muscles lie on its half, x < 0: the subject's right.
        EXPECT_LT(left.insertion.x(), 0.0);
        const Eigen::Vector3d flip(-1.0, 1.0, 1.0);
        EXPECT_TRUE(right.insertion.isApprox(left.insertion.cwiseProduct(flip)));
        EXPECT_TRUE(right.attachment.isApprox(left.attachment.cwiseProduct(flip)));
        EXPECT_EQ(left.fallEnd, right.fallEnd);
        EXPECT_NE(model.parameters[p].description.find("subject's right"), std::string::npos);
        EXPECT_NE(model.parameters[p + 1].description.find("subject's left"), std::string::npos);
    }
    const auto& zygomatic = muscleDeformer(model, "Left_Zygomatic_Major").shape();
    EXPECT_TRUE(zygomatic.insertion.isApprox(Eigen::Vector3d(-1.57, -2.221, 7.82)));
    EXPECT_TRUE(zygomatic.attachment.isApprox(Eigen::Vector3d(-3.805, 0.868, 6.6)));
    EXPECT_EQ(zygomatic.fallStart, 0.1);
    EXPECT_EQ(zygomatic.fallEnd, 4.8);
    EXPECT_EQ(zygomatic.zoneAngleDegrees, 45.0);
}

TEST(WatersFace, ExpressionMacrosAreKept) {
    const fm::io::WatersFace& face = shippedFace();
    ASSERT_EQ(face.macros.size(), 6u);
    EXPECT_EQ(face.macros[0].name, "Happiness");
    EXPECT_EQ(face.macros[5].name, "Disgust");
    ASSERT_EQ(face.macros[0].activations.size(), 18u);
    EXPECT_EQ(face.macros[0].activations[0].first, "Left_Zygomatic_Major");
    EXPECT_DOUBLE_EQ(face.macros[0].activations[0].second, 1.1);
    EXPECT_DOUBLE_EQ(face.macros[3].activations[5].second, 3.9);  // Sadness, frontalis inner
    const std::string& happiness = face.model.metadata.at("macro.Happiness");
    EXPECT_EQ(happiness.rfind("Left_Zygomatic_Major=1.1 Right_Zygomatic_Major=1 ", 0), 0u);
}

// The variant Waters' data were tuned for moves the mouth corner most; the published form,
// with these parameters, moves it only about 0.24 (shared/data/faces/README.md).
TEST(WatersFace, SimpleFaceMovesTheInsertionEndPublishedFormTheBoneEnd) {
    const fm::FaceModel& simple = shippedFace().model;
    fm::io::WatersReadOptions options;
    options.variant = fm::WatersVariant::Published1987;
    const fm::io::WatersFace published = fm::io::readWatersFace(kFaceFolder, options);
    EXPECT_EQ(published.model.metadata.at("muscle-variant"), "Published1987");

    const int corner = fm::io::WatersJaw::kMouthCorner[0];
    const auto moved = [](const fm::FaceModel& model, const char* name) {
        return (model.deform(valuesWith(model, name, 1.0)) - model.neutral.vertices)
            .rowwise()
            .norm()
            .eval();
    };
    const Eigen::VectorXd simpleMoves = moved(simple, "Left_Zygomatic_Major");
    const Eigen::VectorXd publishedMoves = moved(published.model, "Left_Zygomatic_Major");
    Eigen::Index most = 0;
    simpleMoves.maxCoeff(&most);
    // The largest movement is at the mouth corner (lower or upper lip's corner vertex).
    EXPECT_TRUE(most == corner || most == fm::io::WatersJaw::kMouthCorner[1]) << most;
    EXPECT_GT(simpleMoves[corner], 0.9);
    EXPECT_NEAR(publishedMoves[corner], 0.24, 0.01);
    EXPECT_GT(publishedMoves.maxCoeff(), 3.0 * publishedMoves[corner]);
    // Nothing moves on the other side.
    for (int v = 0; v < simple.vertexCount(); ++v) {
        if (simple.neutral.vertices(v, 0) > 0.0) {
            EXPECT_EQ(simpleMoves[v], 0.0) << v;
        }
    }
}

// ---------------------------------------------------------------------------------------
// Hand-computed displacements on a tiny synthetic muscle
//
// Attachment A = (0,0,0), insertion I = (0,2,0): length L = 2, axis +Y.
// fallStart Rs = 0.5, fallEnd Rf = 3, zone angle Omega = 60 degrees, contraction v = 0.8.

fm::WatersMuscleShape syntheticMuscle() {
    fm::WatersMuscleShape shape;
    shape.name = "synthetic";
    shape.attachment = Eigen::Vector3d(0.0, 0.0, 0.0);
    shape.insertion = Eigen::Vector3d(0.0, 2.0, 0.0);
    shape.fallStart = 0.5;
    shape.fallEnd = 3.0;
    shape.zoneAngleDegrees = 60.0;
    return shape;
}

constexpr double kValue = 0.8;

TEST(WatersMuscle, SimpleFaceMatchesHandComputedValues) {
    const fm::WatersMuscleDeformer muscle(0, syntheticMuscle(), fm::WatersVariant::SimpleFace);
    const double k = fm::WatersMuscleDeformer::kSimpleFaceShortening;
    ASSERT_EQ(k, 0.25);

    // Inside, between Rs and L: P = (0.5, 1, 0). D = sqrt(1.25); cos(theta) = 1/D, so
    // theta = atan(0.5) = 26.565 deg; a = cos(theta/60deg * 90deg) = cos(39.8477 deg) = 0.76775;
    // g = D (uniform shortening), so displacement = v k a D (A-P)/D = v k a (A - P)
    //   = 0.8 * 0.25 * 0.76775 * (-0.5, -1, 0) = (-0.076775, -0.153550, 0).
    const double a = std::cos(std::atan(0.5) / (kPi / 3.0) * (kPi / 2.0));
    EXPECT_NEAR(a, 0.76775, 1e-5);
    const Eigen::Vector3d inside = muscle.displacementOf({0.5, 1.0, 0.0}, kValue);
    EXPECT_NEAR(inside.x(), -0.076775, 1e-6);
    EXPECT_NEAR(inside.y(), -0.153550, 1e-6);
    EXPECT_NEAR(inside.z(), 0.0, 1e-12);

    // On the axis at the insertion, P = (0, 2, 0): a = 1, g = L = 2: (0, -v k L, 0) = -0.4 y.
    EXPECT_NEAR(muscle.displacementOf({0.0, 2.0, 0.0}, kValue).y(), -0.4, 1e-12);

    // Beyond the insertion, P = (0, 2.5, 0): g = L cos((2.5-2)/(3-2) * 90deg) = 2 cos(45deg)
    //   = 1.414214, displacement = (0, -0.8*0.25*1.414214, 0) = (0, -0.282843, 0).
    EXPECT_NEAR(muscle.displacementOf({0.0, 2.5, 0.0}, kValue).y(), -0.282843, 1e-6);

    // Next to the bone, P = (0, 0.25, 0): g = D sin(D/Rs * 90deg) = 0.25 sin(45deg) = 0.176777;
    //   displacement = (0, -0.8*0.25*0.176777, 0) = (0, -0.0353553, 0).
    EXPECT_NEAR(muscle.displacementOf({0.0, 0.25, 0.0}, kValue).y(), -0.0353553, 1e-7);

    // On the zone's edge: radial (D = Rf = 3, g = 2 cos 90deg = 0) and angular (theta = 60deg,
    // a = cos 90deg = 0): no movement.
    EXPECT_NEAR(muscle.displacementOf({0.0, 3.0, 0.0}, kValue).norm(), 0.0, 1e-12);
    const Eigen::Vector3d edge(1.5 * std::sin(kPi / 3.0), 1.5 * std::cos(kPi / 3.0), 0.0);
    EXPECT_NEAR(muscle.displacementOf(edge, kValue).norm(), 0.0, 1e-12);
    // Just inside the angular edge it is small but not zero: the pull fades, it does not jump.
    const Eigen::Vector3d nearEdge(1.5 * std::sin(kPi / 3.0 - 0.01),
                                   1.5 * std::cos(kPi / 3.0 - 0.01), 0.0);
    EXPECT_GT(muscle.displacementOf(nearEdge, kValue).norm(), 0.0);
    EXPECT_LT(muscle.displacementOf(nearEdge, kValue).norm(), 0.01);

    // Outside: beyond Rf, outside the cone, behind the attachment, and the attachment itself.
    EXPECT_EQ(muscle.displacementOf({0.0, 3.5, 0.0}, kValue), Eigen::Vector3d::Zero());
    EXPECT_EQ(muscle.displacementOf({1.5, 0.5, 0.0}, kValue), Eigen::Vector3d::Zero());
    EXPECT_EQ(muscle.displacementOf({0.0, -1.0, 0.0}, kValue), Eigen::Vector3d::Zero());
    EXPECT_EQ(muscle.displacementOf({0.0, 0.0, 0.0}, kValue), Eigen::Vector3d::Zero());
}

TEST(WatersMuscle, Published1987MatchesHandComputedValues) {
    const fm::WatersMuscleDeformer muscle(0, syntheticMuscle(), fm::WatersVariant::Published1987);

    // Inside, P = (0.5, 1, 0): D = 1.118034 > Rs, cos(theta) = 1/D = 0.894427;
    //   r = cos((D - Rs)/(Rf - Rs) * 90deg) = cos(0.247214 * 90deg) = cos(22.2492deg) = 0.925546;
    //   displacement = v cos(theta) r (A - P)/D = 0.8 * 0.894427 * 0.925546 * (-0.5,-1,0)/1.118034
    //   = 0.662267 * (-0.447214, -0.894427, 0) = (-0.296175, -0.592349, 0).
    const Eigen::Vector3d inside = muscle.displacementOf({0.5, 1.0, 0.0}, kValue);
    EXPECT_NEAR(inside.x(), -0.296175, 1e-6);
    EXPECT_NEAR(inside.y(), -0.592349, 1e-6);

    // Inside Rs on the axis, P = (0, 0.25, 0): r = cos((1 - 0.25/0.5) * 90deg) = cos 45deg,
    //   displacement = (0, -0.8 * 0.707107, 0) = (0, -0.565685, 0).
    EXPECT_NEAR(muscle.displacementOf({0.0, 0.25, 0.0}, kValue).y(), -0.565685, 1e-6);

    // On the radial edge, D = Rf: r = cos 90deg = 0.
    EXPECT_NEAR(muscle.displacementOf({0.0, 3.0, 0.0}, kValue).norm(), 0.0, 1e-12);
    // Outside: beyond Rf and outside the cone.
    EXPECT_EQ(muscle.displacementOf({0.0, 3.2, 0.0}, kValue), Eigen::Vector3d::Zero());
    EXPECT_EQ(muscle.displacementOf({1.5, 0.5, 0.0}, kValue), Eigen::Vector3d::Zero());
}

TEST(WatersMuscle, SimpleFaceNeverPullsAVertexPastTheAttachment) {
    const fm::FaceModel& model = shippedFace().model;
    for (int p = 0; p < 18; ++p) {
        const auto& muscle = muscleDeformer(model, model.parameters[p].name);
        for (int v = 0; v < model.vertexCount(); ++v) {
            const Eigen::Vector3d point = vertex(model, v);
            const double distance = (point - muscle.shape().attachment).norm();
            EXPECT_LE(muscle.displacementOf(point, 1.0).norm(),
                      fm::WatersMuscleDeformer::kSimpleFaceShortening * distance + 1e-12);
        }
    }
}

// ---------------------------------------------------------------------------------------
// The added jaw

TEST(WatersJaw, MovesTheLowerLipRowAndNotTheUpperLipRow) {
    const fm::io::WatersFace& face = shippedFace();
    const fm::FaceModel& model = face.model;
    const fm::Positions moved = model.deform(valuesWith(model, "jaw_rotation", 1.0));
    const Eigen::Vector3d pivot(0.0, -0.5, 2.3);
    const double angle = 12.0 * kPi / 180.0;
    for (int half : fm::io::WatersJaw::kLowerLipRow) {
        for (int v : {half, face.mirrorOf[static_cast<std::size_t>(half)]}) {
            // A full-weight vertex turns rigidly about the X axis through the pivot:
            // y' = py + dy cos(a) - dz sin(a), z' = pz + dy sin(a) + dz cos(a).
            const Eigen::Vector3d p = vertex(model, v);
            const double dy = p.y() - pivot.y();
            const double dz = p.z() - pivot.z();
            EXPECT_NEAR(moved(v, 0), p.x(), 1e-12);
            EXPECT_NEAR(moved(v, 1), pivot.y() + dy * std::cos(angle) - dz * std::sin(angle),
                        1e-12);
            EXPECT_NEAR(moved(v, 2), pivot.z() + dy * std::sin(angle) + dz * std::cos(angle),
                        1e-12);
            EXPECT_LT(moved(v, 1), p.y() - 1.0);  // the lower lip drops by more than 1
        }
    }
    for (int half : fm::io::WatersJaw::kUpperLipRow) {
        for (int v : {half, face.mirrorOf[static_cast<std::size_t>(half)]}) {
            EXPECT_EQ(Eigen::Vector3d(moved.row(v).transpose()), vertex(model, v)) << v;
        }
    }
    // The two corner vertices move together, so the corner stays closed.
    const int lowerCorner = fm::io::WatersJaw::kMouthCorner[0];
    const int upperCorner = fm::io::WatersJaw::kMouthCorner[1];
    const Eigen::Vector3d lowerMove =
        moved.row(lowerCorner) - model.neutral.vertices.row(lowerCorner);
    const Eigen::Vector3d upperMove =
        moved.row(upperCorner) - model.neutral.vertices.row(upperCorner);
    EXPECT_GT(lowerMove.norm(), 0.3);
    EXPECT_NEAR((lowerMove - upperMove).norm(), 0.0, 0.01);
}

TEST(WatersJaw, WeightsAreZeroAboveTheMouthAndOnTheNeck) {
    const fm::io::WatersFace& face = shippedFace();
    const fm::FaceModel& model = face.model;
    const std::vector<double> weights =
        fm::io::watersJawWeights(model.neutral.vertices, face.mirrorOf);
    for (int v = 0; v < model.vertexCount(); ++v) {
        const double w = weights[static_cast<std::size_t>(v)];
        EXPECT_GE(w, 0.0);
        EXPECT_LE(w, 1.0);
        EXPECT_EQ(w, weights[static_cast<std::size_t>(face.mirrorOf[static_cast<std::size_t>(v)])]);
        if (model.neutral.vertices(v, 1) > -2.19) {  // above the mouth slit
            EXPECT_EQ(w, 0.0) << v;
        }
        if (model.neutral.vertices(v, 1) < -7.0) {  // the neck
            EXPECT_EQ(w, 0.0) << v;
        }
    }
    EXPECT_EQ(weights[38], 1.0);  // the chin, file vertex 39 (0, -5.021, 8.36)
    EXPECT_EQ(weights[1], 1.0);   // the lower lip's middle row, file vertex 2
}

// ---------------------------------------------------------------------------------------
// Bad files

class WatersBadFiles : public ::testing::Test {
  protected:
    void SetUp() override {
        folder_ =
            fs::temp_directory_path() /
            ("facemap-waters-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(folder_);
        fs::create_directories(folder_);
        for (const char* name :
             {"faceline.dat", "index.dat", "muscle.dat", "expression-macros.dat"}) {
            fs::copy_file(kFaceFolder / name, folder_ / name);
        }
    }
    void TearDown() override { fs::remove_all(folder_); }

    // Replaces 1-based line `line` of `name`.
    void replaceLine(const std::string& name, int line, const std::string& text) {
        std::vector<std::string> lines = readLines(name);
        lines.at(static_cast<std::size_t>(line - 1)) = text;
        writeLines(name, lines);
    }
    // Keeps only the first `count` lines of `name`.
    void keepLines(const std::string& name, int count) {
        std::vector<std::string> lines = readLines(name);
        lines.resize(static_cast<std::size_t>(count));
        writeLines(name, lines);
    }

    // Reads the face and returns the error's location; fails if there is none.
    fm::SourceLocation errorOf() {
        try {
            (void)fm::io::readWatersFace(folder_);
        } catch (const fm::Error& error) {
            return error.where();
        }
        ADD_FAILURE() << "no fm::Error";
        return {};
    }

    fs::path folder_;

  private:
    std::vector<std::string> readLines(const std::string& name) {
        std::istringstream in(fm::io::readFile(folder_ / name));
        std::vector<std::string> lines;
        for (std::string line; std::getline(in, line);) {
            lines.push_back(line);
        }
        return lines;
    }
    void writeLines(const std::string& name, const std::vector<std::string>& lines) {
        std::ofstream out(folder_ / name, std::ios::trunc);
        for (const std::string& line : lines) {
            out << line << "\n";
        }
    }
};

TEST_F(WatersBadFiles, TheUntouchedCopyLoads) {
    EXPECT_EQ(fm::io::readWatersFace(folder_).model.vertexCount(), 478);
    // The plugin may be given the faceline.dat itself.
    EXPECT_EQ(fm::io::readWatersFace(folder_ / "faceline.dat").model.vertexCount(), 478);
}

TEST_F(WatersBadFiles, TruncatedFacelineNamesTheLineAfterTheEnd) {
    keepLines("faceline.dat", 200);  // the count line and 199 of 256 rows
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "faceline.dat");
    EXPECT_EQ(where.line, 201);
}

TEST_F(WatersBadFiles, NonNumberInFaceline) {
    replaceLine("faceline.dat", 10, "   -1.570  -2.2x1  8.025");
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "faceline.dat");
    EXPECT_EQ(where.line, 10);
}

TEST_F(WatersBadFiles, ShortRowInFaceline) {
    replaceLine("faceline.dat", 5, "   -0.509  -2.230");
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "faceline.dat");
    EXPECT_EQ(where.line, 5);
}

TEST_F(WatersBadFiles, BadCountInFaceline) {
    replaceLine("faceline.dat", 1, "many");
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "faceline.dat");
    EXPECT_EQ(where.line, 1);
}

TEST_F(WatersBadFiles, VertexIdOutOfRangeInIndex) {
    replaceLine("index.dat", 7, "6  3  14 300");
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "index.dat");
    EXPECT_EQ(where.line, 7);
}

TEST_F(WatersBadFiles, TriangleWithoutMarkerIsMalformed) {
    replaceLine("index.dat", 6, "1000  11  8");  // polygon 5 lost a corner
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "index.dat");
    EXPECT_EQ(where.line, 6);
}

TEST_F(WatersBadFiles, TruncatedIndex) {
    keepLines("index.dat", 100);
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "index.dat");
    EXPECT_EQ(where.line, 101);
}

TEST_F(WatersBadFiles, MalformedFallOffInMuscle) {
    // muscle.dat: line 1 count, 2 blank, 3 name, 4 insertion, 5 attachment, 6 fall-off.
    replaceLine("muscle.dat", 6, " 0.1      4.8    wide    1.0");
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "muscle.dat");
    EXPECT_EQ(where.line, 6);
}

TEST_F(WatersBadFiles, FallEndBeforeFallStartInMuscle) {
    replaceLine("muscle.dat", 11, "4.8      0.1    45.0     1.0");  // Right_Zygomatic_Major
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "muscle.dat");
    EXPECT_EQ(where.line, 11);
}

TEST_F(WatersBadFiles, TruncatedMuscle) {
    keepLines("muscle.dat", 40);
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "muscle.dat");
    EXPECT_EQ(where.line, 41);
}

TEST_F(WatersBadFiles, UnknownMuscleInMacro) {
    replaceLine("expression-macros.dat", 3,
                "Left_Zygomatic_Minor 1.10\tRight_Zygomatic_Major 1.00");
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "expression-macros.dat");
    EXPECT_EQ(where.line, 3);
}

TEST_F(WatersBadFiles, MissingMuscleFileIsNamed) {
    fs::remove(folder_ / "muscle.dat");
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "muscle.dat");
}

TEST_F(WatersBadFiles, AFaceWithoutWatersLipsIsRefused) {
    replaceLine("faceline.dat", 79, "   0.000  -1.000  8.878");  // file vertex 78: upper lip
    const fm::SourceLocation where = errorOf();
    EXPECT_EQ(fs::path(where.file).filename(), "faceline.dat");
}

// ---------------------------------------------------------------------------------------
// Default labels

TEST(WatersRegions, DefaultLabelsLoadAndLieOnTheirSides) {
    const fm::io::WatersFace& face = shippedFace();
    const fm::FaceModel& model = face.model;
    const fm::RegionSet regions = fm::io::loadRegions(kFaceFolder / "waters.regions.json");
    EXPECT_EQ(regions.faceName, "waters");
    EXPECT_EQ(regions.vertexCount, model.vertexCount());
    const std::vector<fm::Region> templates = fm::defaultRegionTemplates();
    ASSERT_EQ(regions.regions.size(), templates.size());
    for (std::size_t r = 0; r < templates.size(); ++r) {
        EXPECT_EQ(regions.regions[r].name, templates[r].name);
        EXPECT_EQ(regions.regions[r].colour, templates[r].colour);
        EXPECT_FALSE(regions.regions[r].vertices.empty());
    }
    const auto xs = [&](const std::string& name) {
        std::vector<double> values;
        for (int v : regions.find(name)->vertices) {
            values.push_back(model.neutral.vertices(v, 0));
        }
        return values;
    };
    for (const char* name : {"left_eye", "left_eyebrow"}) {
        for (double x : xs(name)) {
            EXPECT_GT(x, 0.0) << name;  // the subject's left is +X
        }
    }
    for (const char* name : {"right_eye", "right_eyebrow"}) {
        for (double x : xs(name)) {
            EXPECT_LT(x, 0.0) << name;
        }
    }
    // Mouth and jaw straddle the midline symmetrically; the eyes mirror each other.
    for (const char* name : {"mouth", "jaw"}) {
        const std::vector<int>& ids = regions.find(name)->vertices;
        for (int v : ids) {
            EXPECT_TRUE(std::binary_search(ids.begin(), ids.end(),
                                           face.mirrorOf[static_cast<std::size_t>(v)]))
                << name << " " << v;
        }
    }
    const std::vector<int>& left = regions.find("left_eye")->vertices;
    for (int v : regions.find("right_eye")->vertices) {
        EXPECT_TRUE(std::binary_search(left.begin(), left.end(),
                                       face.mirrorOf[static_cast<std::size_t>(v)]));
    }
    const auto meanY = [&](const std::string& name) {
        double sum = 0.0;
        for (int v : regions.find(name)->vertices) {
            sum += model.neutral.vertices(v, 1);
        }
        return sum / static_cast<double>(regions.find(name)->vertices.size());
    };
    EXPECT_GT(meanY("left_eyebrow"), meanY("left_eye"));
    EXPECT_GT(meanY("left_eye"), meanY("mouth"));
    EXPECT_GT(meanY("mouth"), meanY("jaw"));
}

TEST(WatersRegions, TheirMusclesMoveThem) {
    const fm::FaceModel& model = shippedFace().model;
    const fm::RegionSet regions = fm::io::loadRegions(kFaceFolder / "waters.regions.json");
    // How far each vertex of `region` moves when `parameter` is at 1.
    const auto moves = [&](const std::string& region, const std::string& parameter) {
        const fm::Positions moved = model.deform(valuesWith(model, parameter, 1.0));
        std::vector<double> distances;
        for (int v : regions.find(region)->vertices) {
            distances.push_back((moved.row(v) - model.neutral.vertices.row(v)).norm());
        }
        return distances;
    };
    const auto count = [](const std::vector<double>& distances, double above) {
        return std::count_if(distances.begin(), distances.end(),
                             [&](double d) { return d > above; });
    };
    // The jaw moves every chin vertex fully; the chin is below the lips.
    for (double d : moves("jaw", "jaw_rotation")) {
        EXPECT_GT(d, 1.0);
    }
    // The zygomatic majors move the mouth corners; the jaw moves the lower lip.
    EXPECT_GT(count(moves("mouth", "Left_Zygomatic_Major"), 0.5), 0);
    EXPECT_GT(count(moves("mouth", "Right_Zygomatic_Major"), 0.5), 0);
    EXPECT_GE(count(moves("mouth", "jaw_rotation"), 1.0), 10);
    // The file's Left_ frontalis raises the subject's right brow and not the left one.
    EXPECT_EQ(count(moves("right_eyebrow", "Left_Frontalis_Major"), 0.05), 12);
    EXPECT_EQ(count(moves("left_eyebrow", "Left_Frontalis_Major"), 0.0), 0);
    EXPECT_EQ(count(moves("left_eyebrow", "Right_Frontalis_Major"), 0.05), 12);
    // No brow muscle reaches the mouth, no mouth muscle the eyes.
    EXPECT_EQ(count(moves("mouth", "Left_Frontalis_Major"), 0.0), 0);
    EXPECT_EQ(count(moves("right_eye", "Left_Zygomatic_Major"), 0.0), 0);
}

}  // namespace
