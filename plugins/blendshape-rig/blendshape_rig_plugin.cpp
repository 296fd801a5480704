#include "blendshape_rig_plugin.hpp"

#include <algorithm>
#include <cctype>

#include "facemap/core/error.hpp"
#include "facemap/io/gltf_morph.hpp"
#include "facemap/io/obj_set.hpp"

namespace fm {

namespace {

std::string lowerExtension(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension;
}

bool isGltf(const std::filesystem::path& path) {
    const std::string extension = lowerExtension(path);
    return extension == ".glb" || extension == ".gltf";
}

}  // namespace

bool BlendshapeRigPlugin::canLoad(const std::filesystem::path& path) const {
    return isGltf(path) || io::isObjSet(path);
}

std::unique_ptr<FaceModel> BlendshapeRigPlugin::load(const std::filesystem::path& path,
                                                     const ProgressCallback& progress) const {
    if (isGltf(path)) {
        return std::make_unique<FaceModel>(io::readGltfMorphFace(path, progress));
    }
    if (io::isObjSet(path)) {
        return std::make_unique<FaceModel>(io::readObjSetFace(path, progress));
    }
    throw Error::inFile(path.string(),
                        "the blendshape-rig plugin reads .glb, .gltf, .fmrig "
                        "and folders holding neutral.obj");
}

std::vector<std::string> BlendshapeRigPlugin::filePatterns() const {
    return {"*.glb", "*.gltf", "*.fmrig"};
}

}  // namespace fm
