// glTF morph-weight clips: read through assimp, written as a self-contained .gltf.

#include <assimp/anim.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"
#include "facemap/retarget/clip.hpp"

namespace fm::retarget {
namespace {

using nlohmann::json;

std::string base64(const std::string& bytes) {
    static const char* const alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t word = 0;
        for (std::size_t k = 0; k < 3; ++k) {
            word = (word << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
        }
        for (std::size_t k = 0; k < 4; ++k) {
            out += k <= n ? alphabet[(word >> (18 - 6 * k)) & 63u] : '=';
        }
    }
    return out;
}

// One binary buffer with 4-byte aligned views, and the accessors describing them.
class BufferBuilder {
  public:
    int addFloats(const std::vector<float>& values, const char* type, int components,
                  bool withBounds, int target = 0) {
        const std::size_t offset = bytes_.size();
        bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
        json view{
            {"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}};
        if (target != 0) {
            view["target"] = target;
        }
        views_.push_back(view);
        json accessor{{"bufferView", views_.size() - 1},
                      {"componentType", 5126},
                      {"count", values.size() / static_cast<std::size_t>(components)},
                      {"type", type}};
        if (withBounds && !values.empty()) {
            std::vector<float> low(static_cast<std::size_t>(components), values[0]);
            std::vector<float> high = low;
            for (std::size_t i = 0; i < values.size(); ++i) {
                const std::size_t c = i % static_cast<std::size_t>(components);
                low[c] = std::min(low[c], values[i]);
                high[c] = std::max(high[c], values[i]);
            }
            accessor["min"] = low;
            accessor["max"] = high;
        }
        accessors_.push_back(accessor);
        return static_cast<int>(accessors_.size() - 1);
    }
    int addIndices(const std::vector<std::uint32_t>& values) {
        const std::size_t offset = bytes_.size();
        bytes_.append(reinterpret_cast<const char*>(values.data()),
                      values.size() * sizeof(std::uint32_t));
        views_.push_back({{"buffer", 0},
                          {"byteOffset", offset},
                          {"byteLength", values.size() * sizeof(std::uint32_t)},
                          {"target", 34963}});
        accessors_.push_back({{"bufferView", views_.size() - 1},
                              {"componentType", 5125},
                              {"count", values.size()},
                              {"type", "SCALAR"}});
        return static_cast<int>(accessors_.size() - 1);
    }
    void into(json& document) const {
        document["buffers"] =
            json::array({{{"byteLength", bytes_.size()},
                          {"uri", "data:application/octet-stream;base64," + base64(bytes_)}}});
        document["bufferViews"] = views_;
        document["accessors"] = accessors_;
    }

  private:
    std::string bytes_;
    json views_ = json::array();
    json accessors_ = json::array();
};

std::vector<float> floats(const Positions& p) {
    std::vector<float> out;
    out.reserve(static_cast<std::size_t>(p.rows()) * 3);
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
        for (int c = 0; c < 3; ++c) {
            out.push_back(static_cast<float>(p(i, c)));
        }
    }
    return out;
}

bool linearFace(const FaceModel& face) {
    return !face.deformers.empty() &&
           std::all_of(face.deformers.begin(), face.deformers.end(),
                       [](const auto& d) { return d->kind() == "linear-shape"; });
}

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

}  // namespace

GltfClipInfo writeClipGltf(const std::filesystem::path& path, const FaceModel& face,
                           const Clip& clip) {
    if (clip.frameCount() == 0) {
        throw Error::inFile(path.string(), "the clip has no frame to write");
    }
    // Face parameter of each clip channel (ignoring case), -1 where the face has none.
    std::vector<int> parameterOf;
    for (const std::string& channel : clip.channels) {
        int found = face.parameterIndex(channel);
        for (int k = 0; found < 0 && k < face.parameterCount(); ++k) {
            if (lower(face.parameters[static_cast<std::size_t>(k)].name) == lower(channel)) {
                found = k;
            }
        }
        parameterOf.push_back(found);
    }
    const Eigen::VectorXd neutralValues = face.neutralValues();
    auto pose = [&](int frame) {
        Eigen::VectorXd values = neutralValues;
        for (std::size_t c = 0; c < parameterOf.size(); ++c) {
            if (parameterOf[c] >= 0) {
                values[parameterOf[c]] = clip.values(frame, static_cast<Eigen::Index>(c));
            }
        }
        return values;
    };

    BufferBuilder buffer;
    const Positions base = face.deform(Eigen::VectorXd::Zero(face.parameterCount()));
    const int positionAccessor = buffer.addFloats(floats(base), "VEC3", 3, true, 34962);
    std::vector<std::uint32_t> indices;
    for (const Triangle& t : face.neutral.triangles) {
        for (int v : t) {
            indices.push_back(static_cast<std::uint32_t>(v));
        }
    }
    const int indexAccessor = buffer.addIndices(indices);

    GltfClipInfo info;
    info.baked = !linearFace(face);
    json targets = json::array();
    json names = json::array();
    std::vector<float> weights;  // frames x targets
    const auto frames = static_cast<std::size_t>(clip.frameCount());
    if (!info.baked) {
        // Linear: D(p) = D(0) + sum p_k (D(e_k) - D(0)), so the weights are the values.
        std::vector<int> used;
        for (std::size_t c = 0; c < parameterOf.size(); ++c) {
            if (parameterOf[c] >= 0) {
                used.push_back(static_cast<int>(c));
            }
        }
        for (int c : used) {
            Eigen::VectorXd unit = Eigen::VectorXd::Zero(face.parameterCount());
            unit[parameterOf[static_cast<std::size_t>(c)]] = 1.0;
            const Positions delta = face.deform(unit) - base;
            targets.push_back({{"POSITION", buffer.addFloats(floats(delta), "VEC3", 3, true)}});
            names.push_back(
                face.parameters[static_cast<std::size_t>(parameterOf[static_cast<std::size_t>(c)])]
                    .name);
        }
        for (std::size_t f = 0; f < frames; ++f) {
            const Eigen::VectorXd values = pose(static_cast<int>(f));
            for (int c : used) {
                weights.push_back(
                    static_cast<float>(values[parameterOf[static_cast<std::size_t>(c)]]));
            }
        }
    } else {
        for (std::size_t f = 0; f < frames; ++f) {
            const Positions delta = face.deform(pose(static_cast<int>(f))) - base;
            targets.push_back({{"POSITION", buffer.addFloats(floats(delta), "VEC3", 3, true)}});
            names.push_back("frame_" + std::to_string(f));
        }
        for (std::size_t f = 0; f < frames; ++f) {
            for (std::size_t g = 0; g < frames; ++g) {
                weights.push_back(f == g ? 1.0f : 0.0f);
            }
        }
    }
    info.morphTargets = static_cast<int>(targets.size());
    std::vector<float> times(clip.times.begin(), clip.times.end());
    const int timeAccessor = buffer.addFloats(times, "SCALAR", 1, true);
    const int weightAccessor = buffer.addFloats(weights, "SCALAR", 1, false);

    json primitive{
        {"attributes", {{"POSITION", positionAccessor}}}, {"indices", indexAccessor}, {"mode", 4}};
    json mesh{{"name", face.name}, {"primitives", json::array()}};
    if (!targets.empty()) {
        primitive["targets"] = targets;
        mesh["weights"] = std::vector<double>(targets.size(), 0.0);
        mesh["extras"] = {{"targetNames", names}};
    }
    mesh["primitives"].push_back(primitive);
    json document{{"asset", {{"version", "2.0"}, {"generator", "FaceMap retarget"}}},
                  {"scene", 0},
                  {"scenes", json::array({{{"nodes", {0}}}})},
                  {"nodes", json::array({{{"mesh", 0}, {"name", face.name}}})},
                  {"meshes", json::array({mesh})}};
    if (!targets.empty()) {
        document["animations"] = json::array(
            {{{"name", "retarget"},
              {"samplers", json::array({{{"input", timeAccessor},
                                         {"output", weightAccessor},
                                         {"interpolation", "LINEAR"}}})},
              {"channels",
               json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
    }
    buffer.into(document);
    io::writeFileAtomically(path, document.dump(1));
    return info;
}

Clip readClipGltf(const std::filesystem::path& path) {
    const std::string origin = path.string();
    if (!std::filesystem::exists(path)) {
        throw Error::inFile(origin, "no such file");
    }
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), 0);
    if (scene == nullptr) {
        throw Error::inFile(origin,
                            std::string("assimp cannot read it: ") + importer.GetErrorString());
    }
    const aiMeshMorphAnim* channel = nullptr;
    double ticksPerSecond = 1.0;
    for (unsigned a = 0; a < scene->mNumAnimations && channel == nullptr; ++a) {
        const aiAnimation* animation = scene->mAnimations[a];
        if (animation->mNumMorphMeshChannels > 0) {
            channel = animation->mMorphMeshChannels[0];
            ticksPerSecond = animation->mTicksPerSecond > 0.0 ? animation->mTicksPerSecond : 1.0;
        }
    }
    if (channel == nullptr || channel->mNumKeys == 0) {
        throw Error::inFile(origin, "holds no morph-weight animation");
    }
    // The animated mesh: the one of that name, else the first node of that name's mesh, else
    // the first mesh with morph targets.
    const aiMesh* mesh = nullptr;
    const std::string name = channel->mName.C_Str();
    for (unsigned m = 0; m < scene->mNumMeshes && mesh == nullptr; ++m) {
        if (scene->mMeshes[m]->mNumAnimMeshes > 0 && name == scene->mMeshes[m]->mName.C_Str()) {
            mesh = scene->mMeshes[m];
        }
    }
    if (mesh == nullptr && scene->mRootNode != nullptr) {
        const aiNode* node = scene->mRootNode->FindNode(channel->mName);
        if (node != nullptr && node->mNumMeshes > 0) {
            mesh = scene->mMeshes[node->mMeshes[0]];
        }
    }
    for (unsigned m = 0; m < scene->mNumMeshes && mesh == nullptr; ++m) {
        if (scene->mMeshes[m]->mNumAnimMeshes > 0) {
            mesh = scene->mMeshes[m];
        }
    }
    if (mesh == nullptr || mesh->mNumAnimMeshes == 0) {
        throw Error::inFile(origin, "animates morph weights but has no mesh with morph targets");
    }
    Clip clip;
    for (unsigned t = 0; t < mesh->mNumAnimMeshes; ++t) {
        std::string target = mesh->mAnimMeshes[t]->mName.C_Str();
        clip.channels.push_back(target.empty() ? "target_" + std::to_string(t) : target);
    }
    const auto C = static_cast<Eigen::Index>(clip.channels.size());
    clip.values = Eigen::MatrixXd::Zero(channel->mNumKeys, C);
    for (unsigned k = 0; k < channel->mNumKeys; ++k) {
        const aiMeshMorphKey& key = channel->mKeys[k];
        const double seconds = key.mTime / ticksPerSecond;
        if (!clip.times.empty() && !(seconds > clip.times.back())) {
            throw Error::atField(origin, "/animations",
                                 "key " + std::to_string(k) + " does not come after the previous");
        }
        clip.times.push_back(seconds);
        for (unsigned j = 0; j < key.mNumValuesAndWeights; ++j) {
            if (key.mValues[j] >= static_cast<unsigned>(C)) {
                throw Error::atField(origin, "/animations",
                                     "key " + std::to_string(k) + " weights a morph target " +
                                         std::to_string(key.mValues[j]) + " the mesh lacks");
            }
            clip.values(k, key.mValues[j]) = key.mWeights[j];
        }
    }
    const double first = clip.times.front();
    for (double& t : clip.times) {
        t -= first;
    }
    return clip;
}

}  // namespace fm::retarget
