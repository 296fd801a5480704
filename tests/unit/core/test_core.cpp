#include <gtest/gtest.h>

#include <numbers>

#include "facemap/core/error.hpp"
#include "facemap/core/expression.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/core/region.hpp"

namespace {

// A two-vertex face with one blendshape that moves vertex 1 up by 2 and a jaw rotation.
fm::FaceModel makeTinyFace() {
    fm::FaceModel face;
    face.name = "tiny";
    face.sourcePath = "tiny";
    face.neutral.vertices.resize(2, 3);
    face.neutral.vertices << 0, 0, 0, 1, 0, 0;
    face.parameters.push_back({"lift", 0.0, 1.0, 0.0, "", ""});
    face.parameters.push_back({"jaw", -0.5, 1.0, 0.0, "", ""});
    face.deformers.push_back(std::make_unique<fm::LinearShapeDeformer>(
        0, std::vector<fm::VertexOffset>{{1, Eigen::Vector3d(0, 2, 0)}}));
    face.deformers.push_back(std::make_unique<fm::JawRotationDeformer>(
        1, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), std::numbers::pi / 2,
        std::vector<double>{0.0, 1.0}));
    return face;
}

TEST(FaceModel, LinearShapeAddsItsOffsetTimesTheValue) {
    const fm::FaceModel face = makeTinyFace();
    Eigen::VectorXd values(2);
    values << 0.25, 0.0;
    const fm::Positions moved = face.deform(values);
    EXPECT_DOUBLE_EQ(moved(1, 1), 0.5);
    EXPECT_DOUBLE_EQ(moved(1, 0), 1.0);
    EXPECT_DOUBLE_EQ(moved(0, 1), 0.0);
}

TEST(FaceModel, JawRotationTurnsWeightedVerticesAboutItsAxis) {
    const fm::FaceModel face = makeTinyFace();
    Eigen::VectorXd values(2);
    values << 0.0, 1.0;  // a quarter turn about +Z: (1,0,0) -> (0,1,0)
    const fm::Positions moved = face.deform(values);
    EXPECT_NEAR(moved(1, 0), 0.0, 1e-15);
    EXPECT_NEAR(moved(1, 1), 1.0, 1e-15);
    EXPECT_DOUBLE_EQ(moved(0, 0), 0.0);  // weight 0 stays
}

TEST(FaceModel, DeformRefusesAVectorOfTheWrongSize) {
    const fm::FaceModel face = makeTinyFace();
    EXPECT_THROW((void)face.deform(Eigen::VectorXd::Zero(3)), fm::Error);
}

TEST(Extraction, MakesOneExpressionPerParameterAndIntensityWithinTheRange) {
    const fm::FaceModel face = makeTinyFace();
    fm::ExtractionOptions options;
    options.intensities = {0.5, 1.0, -1.0};
    const fm::ExpressionSet set = fm::extractExpressions(face, options);
    // lift has no negative side: 2 expressions; jaw: 0.5, 1.0 and -0.5 (its full negative side).
    ASSERT_EQ(set.size(), 5);
    EXPECT_EQ(set.label(0), "lift@0.5");
    EXPECT_DOUBLE_EQ(set.expressions[1].intensity, 1.0);
    EXPECT_DOUBLE_EQ(set.expressions[4].intensity, -0.5);
    EXPECT_DOUBLE_EQ(set.expressions[0].positions(1, 1), 1.0);
    EXPECT_EQ(set.expressions[4].parameter, 1);
    EXPECT_NO_THROW(set.validate("set"));
}

TEST(Extraction, SelectsByGlobAndNamesASelectorThatMatchesNothing) {
    const fm::FaceModel face = makeTinyFace();
    EXPECT_EQ(fm::selectParameters(face, {"j*"}), std::vector<int>{1});
    EXPECT_EQ(fm::selectParameters(face, {}), (std::vector<int>{0, 1}));
    fm::FaceModel shaped = makeTinyFace();
    shaped.parameters[0].expressive = false;  // a shape unit: only taken when named
    EXPECT_EQ(fm::selectParameters(shaped, {}), std::vector<int>{1});
    EXPECT_EQ(fm::selectParameters(shaped, {"lift"}), std::vector<int>{0});
    try {
        (void)fm::selectParameters(face, {"brow*"});
        FAIL() << "expected an error";
    } catch (const fm::Error& error) {
        EXPECT_NE(std::string(error.what()).find("'brow*' matches no parameter"),
                  std::string::npos);
    }
}

TEST(Extraction, RefusesZeroOrOutOfRangeIntensities) {
    const fm::FaceModel face = makeTinyFace();
    fm::ExtractionOptions options;
    options.intensities = {0.0};
    EXPECT_THROW((void)fm::extractExpressions(face, options), fm::Error);
    options.intensities = {1.5};
    EXPECT_THROW((void)fm::extractExpressions(face, options), fm::Error);
}

TEST(Extraction, StopsWhenProgressAsksToCancel) {
    const fm::FaceModel face = makeTinyFace();
    EXPECT_THROW((void)fm::extractExpressions(face, {}, [](double, std::string_view) { return false; }),
                 fm::Cancelled);
}

TEST(Glob, MatchesStarsAndQuestionMarks) {
    EXPECT_TRUE(fm::globMatch("AUV*", "AUV11"));
    EXPECT_TRUE(fm::globMatch("*brow*", "outer_brow_raiser"));
    EXPECT_TRUE(fm::globMatch("a?c", "abc"));
    EXPECT_FALSE(fm::globMatch("a?c", "ac"));
    EXPECT_FALSE(fm::globMatch("AUV*", "FAP3"));
    EXPECT_TRUE(fm::globMatch("*", ""));
}

TEST(Regions, NormaliseSortsDeduplicatesAndRejectsBadIds) {
    fm::RegionSet set;
    set.vertexCount = 10;
    set.regions.push_back({"mouth", {1, 2, 3}, {5, 1, 5, 3}});
    set.normalise("labels.json");
    EXPECT_EQ(set.find("mouth")->vertices, (std::vector<int>{1, 3, 5}));
    set.regions.push_back({"jaw", {1, 2, 3}, {10}});
    try {
        set.normalise("labels.json");
        FAIL() << "expected an error";
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().file, "labels.json");
        EXPECT_EQ(error.where().field, "regions/jaw/vertices");
    }
}

TEST(Regions, RejectsDuplicateNames) {
    fm::RegionSet set;
    set.regions.push_back({"mouth", {}, {}});
    set.regions.push_back({"mouth", {}, {}});
    EXPECT_THROW(set.normalise("x"), fm::Error);
}

TEST(Mesh, ValidateNamesTheBadTriangle) {
    fm::Mesh mesh;
    mesh.vertices = fm::Positions::Zero(3, 3);
    mesh.triangles = {{0, 1, 2}, {0, 1, 3}};
    try {
        mesh.validate("m.obj");
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().field, "triangle 1");
    }
    mesh.vertices(1, 2) = std::nan("");
    EXPECT_THROW(mesh.validate("m.obj"), fm::Error);
}

TEST(ErrorMessage, NamesFileAndLine) {
    const fm::Error error = fm::Error::atLine("face.wfm", 12, "expected 3 numbers");
    EXPECT_STREQ(error.what(), "face.wfm:12: expected 3 numbers");
    EXPECT_STREQ(fm::Error::atByte("f.glb", 40, "truncated").what(), "f.glb at byte 40: truncated");
}

}  // namespace
