#pragma once
// The CANDIDE-3 face-model plugin: WFM files through fm::io::readWfm.

#include <QObject>

#include "facemap/plugin/face_model_plugin.hpp"

namespace fm {

class Candide3Plugin final : public QObject, public FaceModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID FACEMAP_FACE_MODEL_PLUGIN_IID FILE "info.json")
    Q_INTERFACES(fm::FaceModelPlugin)

public:
    [[nodiscard]] bool canLoad(const std::filesystem::path& path) const override;
    [[nodiscard]] std::unique_ptr<FaceModel> load(
        const std::filesystem::path& path, const ProgressCallback& progress) const override;
    [[nodiscard]] std::vector<std::string> filePatterns() const override;
};

}  // namespace fm
