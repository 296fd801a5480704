// The glTF morph-target reader against the shipped ARKit-52 head, whose accessors the test
// reads independently from the GLB's raw bytes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>

#include "facemap/core/error.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/io/files.hpp"
#include "facemap/io/gltf_morph.hpp"

namespace {

const std::filesystem::path kArkitGlb =
    std::filesystem::path(FACEMAP_RESOURCES) / "faces/makehuman-arkit52/mh_head_arkit52.glb";
const std::filesystem::path kArkitRegions =
    std::filesystem::path(FACEMAP_RESOURCES) / "faces/makehuman-arkit52/arkit52.regions.json";

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "facemap-test-rig";
    std::filesystem::create_directories(dir);
    return dir / name;
}

void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::ssize(bytes));
}

// A minimal GLB reader of its own: JSON chunk at byte 20, BIN chunk after it, tightly packed
// float/uint32 accessors (what this file uses).
class RawGlb {
  public:
    explicit RawGlb(const std::filesystem::path& path) : bytes_(fm::io::readFile(path)) {
        const std::uint32_t jsonLength = uint32At(12);
        json_ = nlohmann::json::parse(bytes_.substr(20, jsonLength));
        binary_ = 20 + jsonLength + 8;
    }
    const nlohmann::json& json() const { return json_; }
    const std::string& bytes() const { return bytes_; }

    std::vector<float> floats(int accessor) const {
        const auto [offset, count] = locate(accessor, 3);
        std::vector<float> values(count);
        std::memcpy(values.data(), bytes_.data() + offset, count * sizeof(float));
        return values;
    }
    std::vector<std::uint32_t> indices(int accessor) const {
        const auto [offset, count] = locate(accessor, 1);
        std::vector<std::uint32_t> values(count);
        std::memcpy(values.data(), bytes_.data() + offset, count * sizeof(std::uint32_t));
        return values;
    }

  private:
    std::uint32_t uint32At(std::size_t offset) const {
        std::uint32_t value = 0;
        std::memcpy(&value, bytes_.data() + offset, 4);
        return value;
    }
    std::pair<std::size_t, std::size_t> locate(int accessor, int width) const {
        const nlohmann::json& a = json_["accessors"][static_cast<std::size_t>(accessor)];
        const nlohmann::json& view = json_["bufferViews"][a["bufferView"].get<std::size_t>()];
        EXPECT_FALSE(view.contains("byteStride"));
        const std::size_t offset = binary_ + view.value("byteOffset", std::size_t{0}) +
                                   a.value("byteOffset", std::size_t{0});
        return {offset, a["count"].get<std::size_t>() * static_cast<std::size_t>(width)};
    }

    std::string bytes_;
    nlohmann::json json_;
    std::size_t binary_ = 0;
};

// The model is read once for all tests of this file.
const fm::FaceModel& arkit() {
    static const fm::FaceModel model = fm::io::readGltfMorphFace(kArkitGlb);
    return model;
}
const RawGlb& raw() {
    static const RawGlb glb(kArkitGlb);
    return glb;
}

// The face skin: the largest connected part of the triangle graph.
std::vector<bool> skinOf(const fm::Mesh& mesh) {
    std::vector<int> parent(static_cast<std::size_t>(mesh.vertexCount()));
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](int a) {
        while (parent[static_cast<std::size_t>(a)] != a) {
            a = parent[static_cast<std::size_t>(a)] =
                parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
        }
        return a;
    };
    for (const fm::Triangle& t : mesh.triangles) {
        parent[static_cast<std::size_t>(find(t[1]))] = find(t[0]);
        parent[static_cast<std::size_t>(find(t[2]))] = find(t[0]);
    }
    std::map<int, int> sizes;
    for (int v = 0; v < mesh.vertexCount(); ++v) {
        ++sizes[find(v)];
    }
    const int largest = std::max_element(sizes.begin(), sizes.end(), [](auto& a, auto& b) {
                            return a.second < b.second;
                        })->first;
    std::vector<bool> skin(parent.size());
    for (int v = 0; v < mesh.vertexCount(); ++v) {
        skin[static_cast<std::size_t>(v)] = find(v) == largest;
    }
    return skin;
}

const fm::LinearShapeDeformer& shapeOf(const fm::FaceModel& model, const std::string& name) {
    const int index = model.parameterIndex(name);
    EXPECT_GE(index, 0) << name;
    return dynamic_cast<const fm::LinearShapeDeformer&>(
        *model.deformers[static_cast<std::size_t>(index)]);
}

Eigen::VectorXd only(const fm::FaceModel& model, const std::string& name, double value) {
    Eigen::VectorXd values = model.neutralValues();
    values[model.parameterIndex(name)] = value;
    return values;
}

}  // namespace

TEST(ArkitHead, CountsAndTargetNamesInOrder) {
    const fm::FaceModel& model = arkit();
    EXPECT_EQ(model.vertexCount(), 5215);
    EXPECT_EQ(model.neutral.triangleCount(), 10148);
    EXPECT_EQ(model.kind, fm::FaceKind::Shape);
    ASSERT_EQ(model.parameterCount(), 52);
    const nlohmann::json& names = raw().json()["meshes"][0]["extras"]["targetNames"];
    ASSERT_EQ(names.size(), 52u);
    for (int i = 0; i < 52; ++i) {
        const fm::Parameter& p = model.parameters[static_cast<std::size_t>(i)];
        EXPECT_EQ(p.name, names[static_cast<std::size_t>(i)].get<std::string>());
        EXPECT_EQ(p.minimum, 0.0);
        EXPECT_EQ(p.maximum, 1.0);
        EXPECT_EQ(p.neutral, 0.0);
        EXPECT_EQ(p.group, "morph target");
    }
    EXPECT_EQ(model.parameters.front().name, "browDownLeft");
    EXPECT_EQ(model.parameters[24].name, "jawOpen");
    EXPECT_EQ(model.parameters.back().name, "tongueOut");
    EXPECT_EQ(model.deformers.size(), 52u);
}

TEST(ArkitHead, NeutralVerticesAndTrianglesAreTheStoredOnes) {
    const fm::FaceModel& model = arkit();
    const std::vector<float> positions = raw().floats(0);
    const std::vector<std::uint32_t> corners = raw().indices(1);
    ASSERT_EQ(positions.size(), 3u * 5215u);
    for (int v = 0; v < 5215; ++v) {
        for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(model.neutral.vertices(v, c), positions[static_cast<std::size_t>(3 * v + c)])
                << "vertex " << v;
        }
    }
    ASSERT_EQ(corners.size(), 3u * 10148u);
    for (std::size_t t = 0; t < 10148; ++t) {
        for (std::size_t c = 0; c < 3; ++c) {
            ASSERT_EQ(model.neutral.triangles[t][c], static_cast<int>(corners[3 * t + c]));
        }
    }
}

TEST(ArkitHead, JawOpenAtOneIsNeutralPlusTheStoredDeltas) {
    const fm::FaceModel& model = arkit();
    const int jaw = model.parameterIndex("jawOpen");
    const nlohmann::json& target =
        raw().json()["meshes"][0]["primitives"][0]["targets"][static_cast<std::size_t>(jaw)];
    const std::vector<float> deltas = raw().floats(target["POSITION"].get<int>());
    const fm::Positions deformed = model.deform(only(model, "jawOpen", 1.0));
    double worst = 0.0;
    int moved = 0;
    for (int v = 0; v < 5215; ++v) {
        bool nonzero = false;
        for (int c = 0; c < 3; ++c) {
            const double delta = deltas[static_cast<std::size_t>(3 * v + c)];
            nonzero = nonzero || delta != 0.0;
            worst =
                std::max(worst, std::abs(deformed(v, c) - (model.neutral.vertices(v, c) + delta)));
        }
        moved += nonzero ? 1 : 0;
    }
    // assimp adds neutral and delta in float: half a float ulp of coordinates below 16.
    EXPECT_LT(worst, 4.8e-7);
    EXPECT_EQ(static_cast<int>(shapeOf(model, "jawOpen").offsets().size()), moved);
    EXPECT_EQ(moved, 2543);

    // The lower lip's midpoint (vertex 495, the largest jawOpen delta), values looked up in
    // the file:
    // neutral (0, 6.5563, 1.5657), delta (0.004, -0.337, -0.191).
    EXPECT_NEAR(deformed(495, 0), 0.004, 1e-6);
    EXPECT_NEAR(deformed(495, 1), 6.5563 - 0.337, 1e-6);
    EXPECT_NEAR(deformed(495, 2), 1.5657 - 0.191, 1e-6);
    // Half way is half the delta (linear shape).
    const fm::Positions half = model.deform(only(model, "jawOpen", 0.5));
    EXPECT_NEAR(half(495, 1), 6.5563 - 0.5 * 0.337, 1e-6);
}

TEST(ArkitHead, IsInTheCanonicalFrame) {
    const fm::FaceModel& model = arkit();
    const std::vector<bool> skin = skinOf(model.neutral);
    EXPECT_EQ(std::count(skin.begin(), skin.end(), true), 4459);
    // +Z out of the face: the nose tip has the largest z of the skin, on the midline.
    int nose = -1;
    for (int v = 0; v < model.vertexCount(); ++v) {
        if (skin[static_cast<std::size_t>(v)] &&
            (nose < 0 || model.neutral.vertices(v, 2) > model.neutral.vertices(nose, 2))) {
            nose = v;
        }
    }
    EXPECT_EQ(nose, 297);
    EXPECT_NEAR(model.neutral.vertices(nose, 0), 0.0, 1e-9);

    // Centroid of the vertices a target moves most (above 20% of its largest delta).
    const auto centroid = [&](const std::string& name) {
        const auto& offsets = shapeOf(model, name).offsets();
        double largest = 0.0;
        for (const auto& o : offsets) {
            largest = std::max(largest, o.offset.norm());
        }
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int count = 0;
        for (const auto& o : offsets) {
            if (skin[static_cast<std::size_t>(o.vertex)] && o.offset.norm() > 0.2 * largest) {
                sum += model.neutral.vertices.row(o.vertex).transpose();
                ++count;
            }
        }
        return Eigen::Vector3d(sum / count);
    };
    // +Y up: brows above eyes above the nose tip above the mouth above the chin.
    const double nose_y = model.neutral.vertices(nose, 1);
    EXPECT_GT(centroid("browDownLeft").y(), centroid("eyeBlinkLeft").y());
    EXPECT_GT(centroid("eyeBlinkLeft").y(), nose_y);
    EXPECT_GT(nose_y, centroid("mouthRollUpper").y());
    EXPECT_GT(centroid("mouthRollUpper").y(), centroid("jawOpen").y());
    // +X the viewer's right = the subject's left: the *Left targets move x > 0.
    EXPECT_GT(centroid("browDownLeft").x(), 0.1);
    EXPECT_LT(centroid("browDownRight").x(), -0.1);
    EXPECT_GT(centroid("eyeBlinkLeft").x(), 0.1);
    EXPECT_GT(centroid("mouthSmileLeft").x(), 0.1);
    // Opening the jaw moves the lower lip down and back (towards -Z), not up or sideways.
    const auto& jaw = shapeOf(model, "jawOpen").offsets();
    const auto lip = std::find_if(jaw.begin(), jaw.end(), [](auto& o) { return o.vertex == 495; });
    ASSERT_NE(lip, jaw.end());
    EXPECT_LT(lip->offset.y(), -0.3);
    EXPECT_LT(lip->offset.z(), -0.1);
}

// The shipped labels follow the rule documented in resources/faces/makehuman-arkit52/README.md.
TEST(ArkitRegions, FollowTheDocumentedRule) {
    const fm::FaceModel& model = arkit();
    const fm::RegionSet regions = fm::io::loadRegions(kArkitRegions);
    EXPECT_EQ(regions.faceName, "arkit52");
    EXPECT_EQ(regions.vertexCount, 5215);
    const std::vector<bool> skin = skinOf(model.neutral);

    const auto relative = [&](const std::string& name) {
        std::vector<double> size(static_cast<std::size_t>(model.vertexCount()), 0.0);
        double largest = 0.0;
        for (const auto& o : shapeOf(model, name).offsets()) {
            size[static_cast<std::size_t>(o.vertex)] = o.offset.norm();
            if (skin[static_cast<std::size_t>(o.vertex)]) {
                largest = std::max(largest, o.offset.norm());
            }
        }
        for (double& s : size) {
            s /= largest;
        }
        return size;
    };
    using Rules = std::vector<std::pair<std::string, double>>;
    const auto moved = [&](const Rules& rules, int side) {
        std::set<int> chosen;
        for (const auto& [name, threshold] : rules) {
            const std::vector<double> r = relative(name);
            for (int v = 0; v < model.vertexCount(); ++v) {
                const double x = model.neutral.vertices(v, 0);
                if (skin[static_cast<std::size_t>(v)] &&
                    r[static_cast<std::size_t>(v)] >= threshold && (side == 0 || side * x > 0)) {
                    chosen.insert(v);
                }
            }
        }
        return chosen;
    };
    const auto minus = [](std::set<int> a, const std::set<int>& b) {
        for (int v : b) {
            a.erase(v);
        }
        return a;
    };
    std::map<std::string, std::set<int>> expected;
    expected["mouth"] = moved({{"mouthClose", 0.45}, {"mouthPucker", 0.8}}, 0);
    expected["jaw"] = minus(moved({{"jawOpen", 0.3}}, 0), expected["mouth"]);
    for (const auto& [side, word] : {std::pair{1, std::string("Left")}, {-1, "Right"}}) {
        const std::string lower = side > 0 ? "left" : "right";
        const std::set<int> eye =
            moved({{"eyeBlink" + word, 0.1}, {"eyeLookUp" + word, 0.5}}, side);
        expected[lower + "_eye"] = eye;
        expected[lower + "_eyebrow"] = minus(
            moved({{"browDown" + word, 0.5}, {"browOuterUp" + word, 0.5}, {"browInnerUp", 0.5}},
                  side),
            eye);
    }

    const std::vector<fm::Region> templates = fm::defaultRegionTemplates();
    ASSERT_EQ(regions.regions.size(), templates.size());
    for (const fm::Region& wanted : templates) {
        const fm::Region* region = regions.find(wanted.name);
        ASSERT_NE(region, nullptr) << wanted.name;
        EXPECT_EQ(region->colour, wanted.colour) << wanted.name;
        const std::set<int> actual(region->vertices.begin(), region->vertices.end());
        EXPECT_EQ(actual, expected[wanted.name]) << wanted.name;
        EXPECT_GE(actual.size(), 40u) << wanted.name;
    }
    // Sides are the subject's: left regions lie at x > 0.
    for (int v : regions.find("left_eye")->vertices) {
        EXPECT_GT(model.neutral.vertices(v, 0), 0.0);
    }
    // The lower lip's midpoint is mouth, the front of the chin (vertex 1700, midline, 0.29
    // below the lip) jaw, the nose tip no region.
    const auto& mouth = regions.find("mouth")->vertices;
    EXPECT_TRUE(std::binary_search(mouth.begin(), mouth.end(), 495));
    const auto& jaw = regions.find("jaw")->vertices;
    EXPECT_TRUE(std::binary_search(jaw.begin(), jaw.end(), 1700));
    for (const fm::Region& region : regions.regions) {
        EXPECT_FALSE(std::binary_search(region.vertices.begin(), region.vertices.end(), 297));
    }
}

// --- malformed files -------------------------------------------------------------------------

namespace {
fm::Error errorReading(const std::filesystem::path& path) {
    try {
        (void)fm::io::readGltfMorphFace(path);
    } catch (const fm::Error& error) {
        return error;
    }
    ADD_FAILURE() << "no error for " << path;
    return fm::Error("none");
}

std::string patched(std::string bytes, const std::string& from, const std::string& to) {
    EXPECT_EQ(from.size(), to.size());
    const auto at = bytes.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    bytes.replace(at, from.size(), to);
    return bytes;
}
}  // namespace

TEST(GltfErrors, TruncatedGlbNamesFileAndByteOffset) {
    const std::string& bytes = raw().bytes();
    for (const std::size_t size :
         {std::size_t{0}, std::size_t{7}, std::size_t{16}, std::size_t{5000}, bytes.size() - 1}) {
        const auto path = scratch("truncated.glb");
        writeBytes(path, bytes.substr(0, size));
        const fm::Error error = errorReading(path);
        EXPECT_EQ(error.where().file, path.string());
        EXPECT_EQ(error.where().byteOffset, static_cast<std::int64_t>(size)) << error.what();
        EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos) << error.what();
    }
}

TEST(GltfErrors, WrongMagicAndVersionAreNamedAtTheirBytes) {
    const auto magic = scratch("magic.glb");
    writeBytes(magic, "glTX" + raw().bytes().substr(4));
    fm::Error error = errorReading(magic);
    EXPECT_EQ(error.where().file, magic.string());
    EXPECT_EQ(error.where().byteOffset, 0);
    EXPECT_NE(std::string(error.what()).find("magic"), std::string::npos);

    const auto version = scratch("version.glb");
    std::string bytes = raw().bytes();
    bytes[4] = 1;
    writeBytes(version, bytes);
    error = errorReading(version);
    EXPECT_EQ(error.where().byteOffset, 4);
}

TEST(GltfErrors, CorruptedChunkHeaderNamesItsOffset) {
    // The JSON chunk claims more bytes than the file holds.
    std::string bytes = raw().bytes();
    bytes[15] = 0x7F;
    const auto path = scratch("chunk.glb");
    writeBytes(path, bytes);
    fm::Error error = errorReading(path);
    EXPECT_EQ(error.where().byteOffset, 12) << error.what();

    // The first chunk is not JSON.
    bytes = raw().bytes();
    bytes[16] = 'X';
    writeBytes(path, bytes);
    error = errorReading(path);
    EXPECT_EQ(error.where().byteOffset, 16) << error.what();

    // The BIN chunk's type is corrupted: it becomes an unknown chunk and the buffer is gone.
    bytes = raw().bytes();
    std::uint32_t jsonLength = 0;
    std::memcpy(&jsonLength, bytes.data() + 12, 4);
    bytes[20 + jsonLength + 4] = 'Q';
    writeBytes(path, bytes);
    error = errorReading(path);
    EXPECT_EQ(error.where().byteOffset, 20 + jsonLength) << error.what();

    // Garbage inside the JSON text: the byte offset of the bad character in the file.
    bytes = patched(raw().bytes(), "\"asset\":", "\"asset\"#");
    writeBytes(path, bytes);
    error = errorReading(path);
    EXPECT_EQ(error.where().byteOffset, static_cast<std::int64_t>(bytes.find('#'))) << error.what();
}

TEST(GltfErrors, WhatAssimpAcceptsSilentlyIsCaught) {
    const auto path = scratch("silent.glb");
    // A morph target accessor whose count disagrees with its mesh: assimp would keep the
    // target at the neutral.
    writeBytes(path,
               patched(raw().bytes(), "{\"bufferView\":2,\"componentType\":5126,\"count\":5215",
                       "{\"bufferView\":2,\"componentType\":5126,\"count\":5214"));
    fm::Error error = errorReading(path);
    EXPECT_EQ(error.where().file, path.string());
    EXPECT_EQ(error.where().field, "/meshes/0/primitives/0/targets/0/POSITION") << error.what();

    // An index out of range: assimp drops that triangle.
    std::string bytes = raw().bytes();
    std::uint32_t jsonLength = 0;
    std::memcpy(&jsonLength, bytes.data() + 12, 4);
    const std::size_t first =
        20 + jsonLength + 8 + raw().json()["bufferViews"][1]["byteOffset"].get<std::size_t>();
    bytes[first + 3] = 0x10;  // index 0 becomes about 2^28
    writeBytes(path, bytes);
    error = errorReading(path);
    EXPECT_EQ(error.where().field, "/meshes/0/primitives/0/indices") << error.what();
}

TEST(GltfErrors, AssimpFailureNamesTheFile) {
    const auto path = scratch("badtype.glb");
    writeBytes(path, patched(raw().bytes(), "\"componentType\":5126", "\"componentType\":5127"));
    const fm::Error error = errorReading(path);
    EXPECT_EQ(error.where().file, path.string());
    EXPECT_NE(std::string(error.what()).find("assimp"), std::string::npos) << error.what();
}

TEST(GltfErrors, MissingFileNamesIt) {
    const fm::Error error = errorReading(scratch("does-not-exist.glb"));
    EXPECT_NE(error.where().file.find("does-not-exist.glb"), std::string::npos);
}

// --- a hand-made .gltf --------------------------------------------------------------------

namespace {

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t chunk = static_cast<unsigned char>(bytes[i]) << 16;
        if (i + 1 < bytes.size())
            chunk |= static_cast<unsigned char>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size())
            chunk |= static_cast<unsigned char>(bytes[i + 2]);
        out += digits[(chunk >> 18) & 63];
        out += digits[(chunk >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(chunk >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? digits[chunk & 63] : '=';
    }
    return out;
}

// One triangle (0,0,0), (1,0,0), (0,1,0) and one morph target moving vertex 1 by (0, 0.5, 0)
// and vertex 2 by (0, 0, 0.25); the node is translated by (0, 0, 2).
std::string triangleGltf(bool withNames) {
    const std::vector<float> floats = {0, 0, 0, 1, 0,    0, 0, 1, 0,       // positions
                                       0, 0, 0, 0, 0.5f, 0, 0, 0, 0.25f};  // target deltas
    std::string buffer(floats.size() * sizeof(float), '\0');
    std::memcpy(buffer.data(), floats.data(), buffer.size());
    nlohmann::json gltf = {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {{{"mesh", 0}, {"translation", {0.0, 0.0, 2.0}}}}},
        {"meshes",
         {{{"name", "tri"},
           {"primitives",
            {{{"attributes", {{"POSITION", 0}}}, {"targets", {{{"POSITION", 1}}}}}}}}}},
        {"buffers",
         {{{"byteLength", buffer.size()},
           {"uri", "data:application/octet-stream;base64," + base64(buffer)}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
          {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 36}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", 3},
           {"type", "VEC3"},
           {"min", {0, 0, 0}},
           {"max", {1, 1, 0}}},
          {{"bufferView", 1},
           {"componentType", 5126},
           {"count", 3},
           {"type", "VEC3"},
           {"min", {0, 0, 0}},
           {"max", {0, 0.5, 0.25}}}}},
    };
    if (withNames) {
        gltf["meshes"][0]["extras"] = {{"targetNames", {"lift"}}};
    }
    return gltf.dump(2);
}

}  // namespace

TEST(GltfText, ReadsATriangleWithItsTargetAndNodeTransform) {
    const auto path = scratch("triangle.gltf");
    writeBytes(path, triangleGltf(true));
    const fm::FaceModel model = fm::io::readGltfMorphFace(path);
    ASSERT_EQ(model.vertexCount(), 3);
    ASSERT_EQ(model.neutral.triangleCount(), 1);
    EXPECT_EQ(model.neutral.triangles[0], (fm::Triangle{0, 1, 2}));
    EXPECT_EQ(model.neutral.vertices.row(1), Eigen::RowVector3d(1, 0, 2));  // translated
    ASSERT_EQ(model.parameterCount(), 1);
    EXPECT_EQ(model.parameters[0].name, "lift");
    const auto& offsets = shapeOf(model, "lift").offsets();
    ASSERT_EQ(offsets.size(), 2u);  // vertex 0 does not move
    EXPECT_EQ(offsets[0].vertex, 1);
    EXPECT_EQ(offsets[0].offset, Eigen::Vector3d(0, 0.5, 0));  // exact: small coordinates
    EXPECT_EQ(offsets[1].vertex, 2);
    EXPECT_EQ(offsets[1].offset, Eigen::Vector3d(0, 0, 0.25));
    const fm::Positions lifted = model.deform(only(model, "lift", 1.0));
    EXPECT_EQ(lifted.row(2), Eigen::RowVector3d(0, 1, 2.25));
}

TEST(GltfText, UnnamedTargetsGetIndexNames) {
    const auto path = scratch("unnamed.gltf");
    writeBytes(path, triangleGltf(false));
    const fm::FaceModel model = fm::io::readGltfMorphFace(path);
    ASSERT_EQ(model.parameterCount(), 1);
    EXPECT_EQ(model.parameters[0].name, "target_0");
}

TEST(GltfText, MalformedJsonNamesTheLine) {
    const auto path = scratch("broken.gltf");
    std::string text = triangleGltf(true);
    const auto at = text.find("\"scene\"");
    text.insert(at, "@");
    writeBytes(path, text);
    const fm::Error error = errorReading(path);
    EXPECT_EQ(error.where().file, path.string());
    EXPECT_EQ(error.where().line, fm::io::lineOfOffset(text, at));
}
