// OBJ sets: the test quad in tests/data/objset (a folder and a .fmrig manifest) and
// malformed sets written here.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "facemap/core/error.hpp"
#include "facemap/io/obj_set.hpp"

namespace {

const std::filesystem::path kQuad = std::filesystem::path(FACEMAP_TEST_DATA) / "objset";

std::filesystem::path scratchFolder(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "facemap-test-rig" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "targets");
    return dir;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

const std::string kNeutral = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

const fm::LinearShapeDeformer& shapeOf(const fm::FaceModel& model, const std::string& name) {
    const int index = model.parameterIndex(name);
    EXPECT_GE(index, 0) << name;
    return dynamic_cast<const fm::LinearShapeDeformer&>(
        *model.deformers[static_cast<std::size_t>(index)]);
}

fm::Error errorReading(const std::filesystem::path& path) {
    try {
        (void)fm::io::readObjSetFace(path);
    } catch (const fm::Error& error) {
        return error;
    }
    ADD_FAILURE() << "no error for " << path;
    return fm::Error("none");
}

}  // namespace

TEST(ObjSet, FolderGivesTheQuadWithExactDeltas) {
    ASSERT_TRUE(fm::io::isObjSet(kQuad));
    const fm::FaceModel model = fm::io::readObjSetFace(kQuad);
    EXPECT_EQ(model.name, "objset");
    ASSERT_EQ(model.vertexCount(), 4);
    // Vertex order is the file's.
    EXPECT_EQ(model.neutral.vertices.row(0), Eigen::RowVector3d(0, 0, 0));
    EXPECT_EQ(model.neutral.vertices.row(1), Eigen::RowVector3d(1, 0, 0));
    EXPECT_EQ(model.neutral.vertices.row(2), Eigen::RowVector3d(1, 1, 0));
    EXPECT_EQ(model.neutral.vertices.row(3), Eigen::RowVector3d(0, 1, 0));
    // The quad as a fan in the file's corner order.
    ASSERT_EQ(model.neutral.triangleCount(), 2);
    EXPECT_EQ(model.neutral.triangles[0], (fm::Triangle{0, 1, 2}));
    EXPECT_EQ(model.neutral.triangles[1], (fm::Triangle{0, 2, 3}));
    EXPECT_EQ(model.metadata.count("obj.topology"), 0u);

    // Targets by file name order: raise, widen.
    ASSERT_EQ(model.parameterCount(), 2);
    EXPECT_EQ(model.parameters[0].name, "raise");
    EXPECT_EQ(model.parameters[1].name, "widen");
    EXPECT_EQ(model.parameters[1].minimum, 0.0);
    EXPECT_EQ(model.parameters[1].maximum, 1.0);
    const auto& raise = shapeOf(model, "raise").offsets();
    ASSERT_EQ(raise.size(), 1u);
    EXPECT_EQ(raise[0].vertex, 2);
    EXPECT_EQ(raise[0].offset, Eigen::Vector3d(0, 0, 0.25));
    const auto& widen = shapeOf(model, "widen").offsets();
    ASSERT_EQ(widen.size(), 2u);
    EXPECT_EQ(widen[0].vertex, 1);
    EXPECT_EQ(widen[0].offset, Eigen::Vector3d(0.5, 0, 0));
    EXPECT_EQ(widen[1].vertex, 2);
    EXPECT_EQ(widen[1].offset, Eigen::Vector3d(0.5, 0, 0));

    Eigen::VectorXd values(2);
    values << 1.0, 0.5;
    const fm::Positions deformed = model.deform(values);
    EXPECT_EQ(deformed.row(2), Eigen::RowVector3d(1.25, 1, 0.25));
    EXPECT_EQ(deformed.row(3), Eigen::RowVector3d(0, 1, 0));
}

TEST(ObjSet, ManifestNamesOrdersAndRangesTargets) {
    const auto manifest = kQuad / "quad.fmrig";
    ASSERT_TRUE(fm::io::isObjSet(manifest));
    const fm::FaceModel model = fm::io::readObjSetFace(manifest);
    EXPECT_EQ(model.name, "quad");
    EXPECT_EQ(model.title, "Test quad");
    ASSERT_EQ(model.parameterCount(), 2);
    EXPECT_EQ(model.parameters[0].name, "stretch");
    EXPECT_EQ(model.parameters[0].minimum, -1.0);
    EXPECT_EQ(model.parameters[0].maximum, 1.0);
    EXPECT_EQ(model.parameters[1].name, "raise");  // named by its file's stem
    Eigen::VectorXd values(2);
    values << -1.0, 0.0;
    EXPECT_EQ(model.deform(values).row(1), Eigen::RowVector3d(0.5, 0, 0));
}

TEST(ObjSet, NotASetIsNotClaimed) {
    EXPECT_FALSE(fm::io::isObjSet(kQuad / "targets"));
    EXPECT_FALSE(fm::io::isObjSet(kQuad / "neutral.obj"));
}

TEST(ObjErrors, MalformedLineNamesFileAndLine) {
    struct Case {
        std::string text;
        int line;
    };
    const std::vector<Case> cases = {
        {"v 0 0 0\nv 1 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3 4\n", 3},    // not a number
        {"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 9\n", 5},        // no vertex 9
        {"v 0 0 0\nv 1 0 0\n# fine\nv 1 1\nv 0 1 0\nf 1 2 3\n", 4},  // two coordinates
        {"v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\n", 4},                   // two corners
        {"v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1/x 2 3\n", 4},               // bad texture index
        {"v 0 0 0\nv 1 0 0\nv 1 1 0\nvertex 1 2 3\n", 4},            // unknown statement
        {"v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n", 4},                 // OBJ indices start at 1
        {"v 0 0 0\r\nv 1 0 nan\r\n", 2},                             // not finite, CRLF
    };
    for (const Case& c : cases) {
        const auto dir = scratchFolder("malformed");
        writeText(dir / "neutral.obj", c.text);
        writeText(dir / "targets" / "a.obj", kNeutral);
        const fm::Error error = errorReading(dir);
        EXPECT_EQ(error.where().file, (dir / "neutral.obj").string()) << c.text;
        EXPECT_EQ(error.where().line, c.line) << c.text << " -> " << error.what();
    }
}

TEST(ObjErrors, MalformedTargetNamesTheTargetFile) {
    const auto dir = scratchFolder("badtarget");
    writeText(dir / "neutral.obj", kNeutral);
    writeText(dir / "targets" / "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 oops\n");
    const fm::Error error = errorReading(dir);
    EXPECT_EQ(error.where().file, (dir / "targets" / "a.obj").string());
    EXPECT_EQ(error.where().line, 4);
}

TEST(ObjErrors, TargetWithAnotherVertexCountNamesIt) {
    const auto dir = scratchFolder("count");
    writeText(dir / "neutral.obj", kNeutral);
    writeText(dir / "targets" / "a.obj", kNeutral);
    writeText(dir / "targets" / "b.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\n");
    const fm::Error error = errorReading(dir);
    EXPECT_EQ(error.where().file, (dir / "targets" / "b.obj").string());
    EXPECT_NE(std::string(error.what()).find("3 vertices"), std::string::npos) << error.what();
}

TEST(ObjErrors, TargetWithOtherFacesNamesTheLine) {
    const auto dir = scratchFolder("faces");
    writeText(dir / "neutral.obj", kNeutral);
    writeText(dir / "targets" / "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 4 3\n");
    const fm::Error error = errorReading(dir);
    EXPECT_EQ(error.where().file, (dir / "targets" / "a.obj").string());
    EXPECT_EQ(error.where().line, 5);
}

TEST(ObjErrors, ManifestProblemsNameTheField) {
    const auto dir = scratchFolder("manifest");
    writeText(dir / "neutral.obj", kNeutral);
    writeText(dir / "a.obj", kNeutral);
    writeText(dir / "rig.fmrig", R"({"format": "facemap.obj-set", "version": 1,
        "neutral": "neutral.obj", "targets": [{"name": "a", "file": "a.obj", "min": 1}]})");
    fm::Error error = errorReading(dir / "rig.fmrig");
    EXPECT_EQ(error.where().field, "/targets/0") << error.what();

    writeText(dir / "rig.fmrig", R"({"format": "facemap.obj-set", "version": 1,
        "neutral": "neutral.obj", "targets": ["a.obj", {"name": "a", "file": "a.obj"}]})");
    error = errorReading(dir / "rig.fmrig");
    EXPECT_EQ(error.where().field, "/targets/1") << error.what();

    writeText(dir / "rig.fmrig", R"({"format": "facemap.obj-set", "version": 1,
        "neutral": "missing.obj", "targets": ["a.obj"]})");
    error = errorReading(dir / "rig.fmrig");
    EXPECT_EQ(error.where().file, (dir / "missing.obj").string()) << error.what();
}

TEST(ObjErrors, FolderWithoutTargetsIsRefused) {
    const auto dir = scratchFolder("notargets");
    writeText(dir / "neutral.obj", kNeutral);
    const fm::Error error = errorReading(dir);
    EXPECT_EQ(error.where().file, dir.string());
}

// OpenMesh cannot add a face over an edge two faces already use in the same direction; it
// then appends duplicated vertices. The reader keeps the file's vertices and faces anyway.
TEST(ObjTopology, NonManifoldFacesAreKeptAsWritten) {
    const auto dir = scratchFolder("nonmanifold");
    const std::string text =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 -1 0\n"
        "f 1 2 3 4\nf 1 2 5\n";  // edge 1->2 again, in the same direction
    writeText(dir / "neutral.obj", text);
    writeText(dir / "targets" / "a.obj",
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 -1 1\nf 1 2 3 4\nf 1 2 5\n");
    const fm::FaceModel model = fm::io::readObjSetFace(dir);
    EXPECT_EQ(model.vertexCount(), 5);
    ASSERT_EQ(model.neutral.triangleCount(), 3);
    EXPECT_EQ(model.neutral.triangles[2], (fm::Triangle{0, 1, 4}));
    ASSERT_EQ(model.metadata.count("obj.topology"), 1u);
    EXPECT_NE(model.metadata.at("obj.topology").find("OpenMesh"), std::string::npos);
    const auto& offsets = shapeOf(model, "a").offsets();
    ASSERT_EQ(offsets.size(), 1u);
    EXPECT_EQ(offsets[0].vertex, 4);
    EXPECT_EQ(offsets[0].offset, Eigen::Vector3d(0, 0, 1));
}
