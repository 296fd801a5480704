#include "facemap/io/gltf_morph.hpp"

#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <exception>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <vector>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"

namespace fm::io {

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;     // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;    // "JSON"
constexpr std::uint32_t kChunkBinary = 0x004E4942;  // "BIN\0"
constexpr std::uint64_t kGlbHeaderSize = 12;
constexpr std::uint64_t kChunkHeaderSize = 8;

std::uint32_t readUint32(std::string_view bytes, std::uint64_t offset) {
    // GLB is little-endian whatever the machine; assemble the bytes explicitly.
    std::uint32_t value = 0;
    for (int i = 3; i >= 0; --i) {
        value = (value << 8) | static_cast<unsigned char>(bytes[offset + static_cast<unsigned>(i)]);
    }
    return value;
}

std::string chunkTypeName(std::uint32_t type) {
    static const char* hex = "0123456789ABCDEF";
    std::string name;
    for (int i = 0; i < 4; ++i) {
        const auto c = static_cast<unsigned char>((type >> (8 * i)) & 0xFF);
        if (c >= 32 && c < 127) {
            name += static_cast<char>(c);
        } else {
            name += std::string("\\x") + hex[c >> 4] + hex[c & 15];
        }
    }
    return name;
}

bool isGlbFile(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    for (char& c : extension) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return extension == ".glb";
}

// The glTF JSON of either container; errors name a byte offset (.glb) or a line (.gltf).
nlohmann::json parseGltfJson(std::string_view text, const std::string& origin,
                             std::optional<std::uint64_t> offsetInFile,
                             std::string_view wholeFile) {
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& error) {
        const std::size_t at = error.byte > 0 ? error.byte - 1 : 0;
        std::string reason = error.what();
        if (const auto colon = reason.rfind(": "); colon != std::string::npos) {
            reason = reason.substr(colon + 2);
        }
        if (offsetInFile) {
            throw Error::atByte(origin, static_cast<std::int64_t>(*offsetInFile + at),
                                "malformed glTF JSON chunk: " + reason);
        }
        throw Error::atLine(origin, lineOfOffset(wholeFile, at), "malformed glTF JSON: " + reason);
    }
}

// Names from the JSON's meshes[*].extras.targetNames, in assimp's mesh order: assimp makes
// one aiMesh per primitive, mesh by mesh, so the k-th aiMesh belongs to the glTF mesh whose
// primitives cover k.
std::vector<std::vector<std::string>> targetNamesPerPrimitive(const nlohmann::json& gltf) {
    std::vector<std::vector<std::string>> names;
    if (!gltf.is_object() || !gltf.contains("meshes") || !gltf["meshes"].is_array()) {
        return names;
    }
    for (const nlohmann::json& mesh : gltf["meshes"]) {
        std::vector<std::string> meshNames;
        if (mesh.is_object() && mesh.contains("extras") && mesh["extras"].is_object()) {
            const nlohmann::json& extras = mesh["extras"];
            if (extras.contains("targetNames") && extras["targetNames"].is_array()) {
                for (const nlohmann::json& name : extras["targetNames"]) {
                    meshNames.push_back(name.is_string() ? name.get<std::string>() : "");
                }
            }
        }
        const std::size_t primitives =
            mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array()
                ? mesh["primitives"].size()
                : 0;
        for (std::size_t p = 0; p < primitives; ++p) {
            names.push_back(meshNames);
        }
    }
    return names;
}

// What the JSON says each primitive holds, in assimp's mesh order (one aiMesh per primitive),
// to catch what assimp accepts silently: a target accessor of the wrong count (assimp then
// leaves the target at the neutral) or indices out of range (assimp drops those triangles).
struct DeclaredPrimitive {
    std::string pointer;  // "/meshes/0/primitives/0"
    long positions = -1;  // POSITION accessor count, -1 if not stated
    long triangles = -1;  // from the index (or position) count and the mode, -1 if not triangles
    std::vector<std::pair<std::string, long>> targets;  // pointer and count of each POSITION
};

long accessorCount(const nlohmann::json& gltf, const nlohmann::json& index) {
    if (!index.is_number_unsigned() || !gltf.contains("accessors") ||
        !gltf["accessors"].is_array()) {
        return -1;
    }
    const auto i = index.get<std::size_t>();
    if (i >= gltf["accessors"].size()) {
        return -1;
    }
    const nlohmann::json& accessor = gltf["accessors"][i];
    if (!accessor.is_object() || !accessor.contains("count") ||
        !accessor["count"].is_number_unsigned()) {
        return -1;
    }
    return accessor["count"].get<long>();
}

std::vector<DeclaredPrimitive> declaredPrimitives(const nlohmann::json& gltf) {
    std::vector<DeclaredPrimitive> declared;
    if (!gltf.contains("meshes") || !gltf["meshes"].is_array()) {
        return declared;
    }
    for (std::size_t m = 0; m < gltf["meshes"].size(); ++m) {
        const nlohmann::json& mesh = gltf["meshes"][m];
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) {
            continue;
        }
        for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
            const nlohmann::json& primitive = mesh["primitives"][p];
            DeclaredPrimitive entry;
            entry.pointer = "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
            if (!primitive.is_object()) {
                declared.push_back(entry);
                continue;
            }
            if (primitive.contains("attributes") && primitive["attributes"].is_object() &&
                primitive["attributes"].contains("POSITION")) {
                entry.positions = accessorCount(gltf, primitive["attributes"]["POSITION"]);
            }
            const long corners = primitive.contains("indices")
                                     ? accessorCount(gltf, primitive["indices"])
                                     : entry.positions;
            const long mode = primitive.contains("mode") && primitive["mode"].is_number_unsigned()
                                  ? primitive["mode"].get<long>()
                                  : 4;
            if (corners >= 0) {
                if (mode == 4) {
                    entry.triangles = corners / 3;
                } else if (mode == 5 || mode == 6) {
                    entry.triangles = std::max(0L, corners - 2);
                }
            }
            if (primitive.contains("targets") && primitive["targets"].is_array()) {
                for (std::size_t t = 0; t < primitive["targets"].size(); ++t) {
                    const nlohmann::json& target = primitive["targets"][t];
                    const long count = target.is_object() && target.contains("POSITION")
                                           ? accessorCount(gltf, target["POSITION"])
                                           : -1;
                    entry.targets.emplace_back(
                        entry.pointer + "/targets/" + std::to_string(t) + "/POSITION", count);
                }
            }
            declared.push_back(std::move(entry));
        }
    }
    return declared;
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
    Eigen::Matrix4d out;
    out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
        m.d4;
    return out;
}

// World transform of each aiMesh: of the first node that shows it (identity if none).
void collectMeshTransforms(const aiNode* node, const Eigen::Matrix4d& parent,
                           std::map<unsigned, Eigen::Matrix4d>& transforms) {
    const Eigen::Matrix4d world = parent * toEigen(node->mTransformation);
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
        transforms.emplace(node->mMeshes[i], world);
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
        collectMeshTransforms(node->mChildren[c], world, transforms);
    }
}

bool hasTriangles(const aiMesh& mesh) {
    return (mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0;
}

// In a .glb, buffer 0 without a uri is the BIN chunk; it must be there and large enough.
void checkGlbBuffer(const nlohmann::json& gltf, const GlbContainer& container,
                    const std::string& origin) {
    if (!gltf.is_object() || !gltf.contains("buffers") || !gltf["buffers"].is_array() ||
        gltf["buffers"].empty() || !gltf["buffers"][0].is_object() ||
        gltf["buffers"][0].contains("uri")) {
        return;
    }
    const std::uint64_t chunkEnd = container.jsonOffset + container.json.size();
    if (container.binaryOffset == 0) {  // no BIN chunk
        throw Error::atByte(origin, static_cast<std::int64_t>(chunkEnd),
                            "buffer 0 has no uri, so the GLB needs a 'BIN' chunk here; "
                            "there is none");
    }
    const nlohmann::json length = gltf["buffers"][0].value("byteLength", nlohmann::json());
    if (length.is_number_unsigned() && length.get<std::uint64_t>() > container.binary.size()) {
        throw Error::atByte(origin, static_cast<std::int64_t>(container.binaryOffset - 8),
                            "the 'BIN' chunk holds " + std::to_string(container.binary.size()) +
                                " bytes, buffer 0 declares " +
                                std::to_string(length.get<std::uint64_t>()));
    }
}

}  // namespace

GlbContainer checkGlbContainer(std::string_view bytes, const std::string& origin) {
    const std::uint64_t size = bytes.size();
    if (size < kGlbHeaderSize) {
        throw Error::atByte(
            origin, static_cast<std::int64_t>(size),
            "truncated GLB: the 12-byte header ends after " + std::to_string(size) + " bytes");
    }
    if (readUint32(bytes, 0) != kGlbMagic) {
        throw Error::atByte(origin, 0,
                            "not a GLB file: the magic is '" + chunkTypeName(readUint32(bytes, 0)) +
                                "', expected 'glTF'");
    }
    const std::uint32_t version = readUint32(bytes, 4);
    if (version != 2) {
        throw Error::atByte(origin, 4,
                            "GLB container version " + std::to_string(version) +
                                " is not supported (glTF 2.0 needs version 2)");
    }
    const std::uint64_t declared = readUint32(bytes, 8);
    if (declared < size) {
        throw Error::atByte(origin, static_cast<std::int64_t>(declared),
                            "the GLB header declares " + std::to_string(declared) +
                                " bytes but the file has " + std::to_string(size) +
                                " (trailing bytes after the declared end)");
    }
    if (declared > size) {
        throw Error::atByte(origin, static_cast<std::int64_t>(size),
                            "truncated GLB: the header declares " + std::to_string(declared) +
                                " bytes but the file ends after " + std::to_string(size));
    }

    GlbContainer container;
    bool haveJson = false;
    bool haveBinary = false;
    std::uint64_t offset = kGlbHeaderSize;
    while (offset < size) {
        if (size - offset < kChunkHeaderSize) {
            throw Error::atByte(origin, static_cast<std::int64_t>(offset),
                                "truncated GLB: a chunk header needs 8 bytes, " +
                                    std::to_string(size - offset) + " remain");
        }
        const std::uint64_t length = readUint32(bytes, offset);
        const std::uint32_t type = readUint32(bytes, offset + 4);
        const std::uint64_t data = offset + kChunkHeaderSize;
        if (length > size - data) {
            throw Error::atByte(origin, static_cast<std::int64_t>(offset),
                                "chunk '" + chunkTypeName(type) + "' declares " +
                                    std::to_string(length) + " bytes but only " +
                                    std::to_string(size - data) + " follow its header");
        }
        if (length % 4 != 0) {
            throw Error::atByte(origin, static_cast<std::int64_t>(offset),
                                "chunk '" + chunkTypeName(type) + "' has length " +
                                    std::to_string(length) + ", not a multiple of 4");
        }
        if (!haveJson) {
            if (type != kChunkJson) {
                throw Error::atByte(
                    origin, static_cast<std::int64_t>(offset + 4),
                    "the first GLB chunk must be 'JSON', found '" + chunkTypeName(type) + "'");
            }
            container.json = bytes.substr(data, length);
            container.jsonOffset = data;
            haveJson = true;
        } else if (type == kChunkBinary) {
            if (haveBinary) {
                throw Error::atByte(origin, static_cast<std::int64_t>(offset + 4),
                                    "a second 'BIN' chunk (GLB allows one)");
            }
            if (container.jsonOffset + container.json.size() + kChunkHeaderSize != data) {
                throw Error::atByte(origin, static_cast<std::int64_t>(offset + 4),
                                    "the 'BIN' chunk must directly follow the 'JSON' chunk");
            }
            container.binary = bytes.substr(data, length);
            container.binaryOffset = data;
            haveBinary = true;
        } else if (type == kChunkJson) {
            throw Error::atByte(origin, static_cast<std::int64_t>(offset + 4),
                                "a second 'JSON' chunk (GLB allows one)");
        }
        // Other chunk types are reserved for extensions and skipped, as the spec asks.
        offset = data + length;
    }
    if (!haveJson) {
        throw Error::atByte(origin, static_cast<std::int64_t>(kGlbHeaderSize),
                            "truncated GLB: no 'JSON' chunk after the header");
    }
    return container;
}

FaceModel readGltfMorphFace(const std::filesystem::path& path, const ProgressCallback& progress) {
    const std::string origin = path.string();
    const std::string bytes = readFile(path);
    nlohmann::json gltf;
    if (isGlbFile(path)) {
        const GlbContainer container = checkGlbContainer(bytes, origin);
        gltf = parseGltfJson(container.json, origin, container.jsonOffset, bytes);
        checkGlbBuffer(gltf, container, origin);
    } else {
        gltf = parseGltfJson(bytes, origin, std::nullopt, bytes);
    }
    if (!gltf.is_object()) {
        throw Error::inFile(origin, "the glTF JSON is not an object");
    }
    if (!reportProgress(progress, 0.05, "reading glTF with assimp")) {
        throw Cancelled{};
    }

    Assimp::Importer importer;
    const aiScene* scene = nullptr;
    try {
        // No post-processing: vertices stay exactly as stored, in the stored order.
        scene = importer.ReadFile(origin, 0);
    } catch (const std::exception& error) {
        throw Error::inFile(origin, std::string("assimp failed: ") + error.what());
    }
    if (scene == nullptr || scene->mRootNode == nullptr) {
        throw Error::inFile(
            origin, std::string("assimp cannot read the file: ") + importer.GetErrorString());
    }
    if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
        throw Error::inFile(origin, "assimp read an incomplete scene (no usable mesh data)");
    }

    // Compare assimp's meshes with what the JSON declares (only when they pair up one to one).
    const std::vector<DeclaredPrimitive> declared = declaredPrimitives(gltf);
    if (declared.size() == scene->mNumMeshes) {
        for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
            const aiMesh& mesh = *scene->mMeshes[m];
            const DeclaredPrimitive& expected = declared[m];
            if (expected.positions >= 0 &&
                expected.positions != static_cast<long>(mesh.mNumVertices)) {
                throw Error::atField(origin, expected.pointer + "/attributes/POSITION",
                                     "declares " + std::to_string(expected.positions) +
                                         " vertices, assimp read " +
                                         std::to_string(mesh.mNumVertices));
            }
            long triangles = 0;
            for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
                triangles += mesh.mFaces[f].mNumIndices == 3 ? 1 : 0;
            }
            if (expected.triangles >= 0 && expected.triangles != triangles) {
                throw Error::atField(origin, expected.pointer + "/indices",
                                     "declares " + std::to_string(expected.triangles) +
                                         " triangles, assimp read " + std::to_string(triangles) +
                                         " (an index out of range?)");
            }
            for (const auto& [pointer, count] : expected.targets) {
                if (count >= 0 && count != static_cast<long>(mesh.mNumVertices)) {
                    throw Error::atField(origin, pointer,
                                         "the morph target has " + std::to_string(count) +
                                             " positions, its mesh has " +
                                             std::to_string(mesh.mNumVertices) + " vertices");
                }
            }
        }
    }

    std::map<unsigned, Eigen::Matrix4d> transforms;
    collectMeshTransforms(scene->mRootNode, Eigen::Matrix4d::Identity(), transforms);
    const std::vector<std::vector<std::string>> jsonNames = targetNamesPerPrimitive(gltf);

    std::vector<unsigned> meshes;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        if (hasTriangles(*scene->mMeshes[m])) {
            meshes.push_back(m);
        }
    }
    if (meshes.empty()) {
        throw Error::inFile(origin, "the file holds no triangle mesh");
    }
    const unsigned targetCount = scene->mMeshes[meshes.front()]->mNumAnimMeshes;

    FaceModel model;
    model.name = path.stem().string();
    model.kind = FaceKind::Shape;
    model.sourcePath = origin;
    const std::string firstMeshName = scene->mMeshes[meshes.front()]->mName.C_Str();
    model.title =
        firstMeshName.empty() ? model.name : model.name + " (glTF mesh '" + firstMeshName + "')";

    int vertexTotal = 0;
    std::size_t triangleTotal = 0;
    for (unsigned m : meshes) {
        const aiMesh& mesh = *scene->mMeshes[m];
        if (mesh.mNumAnimMeshes != targetCount) {
            throw Error::atField(origin, "mesh " + std::string(mesh.mName.C_Str()),
                                 "has " + std::to_string(mesh.mNumAnimMeshes) +
                                     " morph targets, the first mesh has " +
                                     std::to_string(targetCount));
        }
        vertexTotal += static_cast<int>(mesh.mNumVertices);
        triangleTotal += mesh.mNumFaces;
    }
    model.neutral.vertices.resize(vertexTotal, 3);
    model.neutral.triangles.reserve(triangleTotal);

    // Per target, the offsets gathered over all meshes.
    std::vector<std::vector<VertexOffset>> offsets(targetCount);
    std::vector<std::string> names(targetCount);
    bool transformed = false;
    int base = 0;
    for (std::size_t k = 0; k < meshes.size(); ++k) {
        const aiMesh& mesh = *scene->mMeshes[meshes[k]];
        const auto found = transforms.find(meshes[k]);
        const Eigen::Matrix4d world =
            found == transforms.end() ? Eigen::Matrix4d::Identity() : found->second;
        const bool identity = world.isIdentity(0.0);
        transformed = transformed || !identity;
        const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
        const Eigen::Vector3d translation = world.topRightCorner<3, 1>();

        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            Eigen::Vector3d p(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z);
            if (!identity) {
                p = linear * p + translation;
            }
            model.neutral.vertices.row(base + static_cast<int>(v)) = p.transpose();
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) {
                continue;  // a point or line in a mixed primitive: not part of the surface
            }
            Triangle triangle{};
            for (int c = 0; c < 3; ++c) {
                if (face.mIndices[c] >= mesh.mNumVertices) {
                    throw Error::atField(origin, "mesh " + std::string(mesh.mName.C_Str()),
                                         "triangle " + std::to_string(f) + " references vertex " +
                                             std::to_string(face.mIndices[c]) + " of " +
                                             std::to_string(mesh.mNumVertices));
                }
                triangle[static_cast<std::size_t>(c)] = base + static_cast<int>(face.mIndices[c]);
            }
            model.neutral.triangles.push_back(triangle);
        }

        for (unsigned t = 0; t < targetCount; ++t) {
            const aiAnimMesh& target = *mesh.mAnimMeshes[t];
            if (target.mNumVertices != mesh.mNumVertices || target.mVertices == nullptr) {
                throw Error::atField(origin, "morph target " + std::to_string(t),
                                     "has " + std::to_string(target.mNumVertices) +
                                         " positions, its mesh has " +
                                         std::to_string(mesh.mNumVertices) + " vertices");
            }
            std::string name = target.mName.C_Str();
            if (name.empty() && meshes[k] < jsonNames.size() && t < jsonNames[meshes[k]].size()) {
                name = jsonNames[meshes[k]][t];
            }
            if (names[t].empty()) {
                names[t] = name;
            }
            for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
                // assimp stores neutral + delta; take the delta back out.
                Eigen::Vector3d delta(
                    static_cast<double>(target.mVertices[v].x) - mesh.mVertices[v].x,
                    static_cast<double>(target.mVertices[v].y) - mesh.mVertices[v].y,
                    static_cast<double>(target.mVertices[v].z) - mesh.mVertices[v].z);
                if (delta.isZero(0.0)) {
                    continue;
                }
                if (!identity) {
                    delta = linear * delta;
                }
                offsets[t].push_back({base + static_cast<int>(v), delta});
            }
        }
        base += static_cast<int>(mesh.mNumVertices);
        if (!reportProgress(
                progress,
                0.1 + 0.85 * static_cast<double>(k + 1) / static_cast<double>(meshes.size()),
                "reading morph targets")) {
            throw Cancelled{};
        }
    }

    std::set<std::string> seen;
    for (unsigned t = 0; t < targetCount; ++t) {
        std::string name = names[t].empty() ? "target_" + std::to_string(t) : names[t];
        if (!seen.insert(name).second) {
            throw Error::atField(origin, "morph target " + std::to_string(t),
                                 "two morph targets are named '" + name + "'");
        }
        Parameter parameter;
        parameter.name = name;
        parameter.minimum = 0.0;
        parameter.maximum = 1.0;
        parameter.neutral = 0.0;
        parameter.group = "morph target";
        parameter.description = "glTF morph target " + std::to_string(t);
        model.parameters.push_back(std::move(parameter));
        model.deformers.push_back(
            std::make_unique<LinearShapeDeformer>(static_cast<int>(t), std::move(offsets[t])));
    }

    model.metadata["format"] = isGlbFile(path) ? "glTF 2.0 binary (.glb)" : "glTF 2.0 (.gltf)";
    if (gltf.contains("asset") && gltf["asset"].is_object()) {
        for (const char* key : {"generator", "copyright"}) {
            if (gltf["asset"].contains(key) && gltf["asset"][key].is_string()) {
                model.metadata[std::string("gltf.") + key] = gltf["asset"][key].get<std::string>();
            }
        }
    }
    model.metadata["frame"] =
        std::string("glTF axes (+Y up, front +Z) are the canonical frame: no rotation") +
        (transformed ? "; node transforms applied" : "");
    model.metadata["units"] = "as stored in the file (not rescaled)";

    model.validate();
    reportProgress(progress, 1.0, "glTF read");
    return model;
}

}  // namespace fm::io
