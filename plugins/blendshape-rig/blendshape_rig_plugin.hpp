#pragma once
// The blendshape-rig face-model plugin: glTF 2.0 morph targets and OBJ sets as faces.

#include <QObject>

#include "facemap/plugin/face_model_plugin.hpp"

namespace fm {

class BlendshapeRigPlugin : public QObject, public FaceModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID FACEMAP_FACE_MODEL_PLUGIN_IID FILE "info.json")
    Q_INTERFACES(fm::FaceModelPlugin)

  public:
    // .glb and .gltf files, .fmrig manifests, and folders holding neutral.obj.
    [[nodiscard]] bool canLoad(const std::filesystem::path& path) const override;
    [[nodiscard]] std::unique_ptr<FaceModel> load(
        const std::filesystem::path& path, const ProgressCallback& progress = {}) const override;
    [[nodiscard]] std::vector<std::string> filePatterns() const override;
};

}  // namespace fm
