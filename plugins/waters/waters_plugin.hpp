#pragma once
// The Waters muscle-face plugin: a folder of Waters' .dat files through fm::io::readWatersFace.

#include <QObject>

#include "facemap/plugin/face_model_plugin.hpp"

namespace fm {

class WatersPlugin final : public QObject, public FaceModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID FACEMAP_FACE_MODEL_PLUGIN_IID FILE "info.json")
    Q_INTERFACES(fm::FaceModelPlugin)

  public:
    // A folder that holds faceline.dat, or a faceline.dat file itself.
    [[nodiscard]] bool canLoad(const std::filesystem::path& path) const override;
    [[nodiscard]] std::unique_ptr<FaceModel> load(const std::filesystem::path& path,
                                                  const ProgressCallback& progress) const override;
    [[nodiscard]] std::vector<std::string> filePatterns() const override;
};

}  // namespace fm
