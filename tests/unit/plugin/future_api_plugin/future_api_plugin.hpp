#pragma once
// Test fixture: a well-formed plugin whose info.json names plugin API 99, which the manager
// must refuse before creating it.

#include <QObject>

#include "facemap/plugin/face_model_plugin.hpp"

class FutureApiTestPlugin final : public QObject, public fm::FaceModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID FACEMAP_FACE_MODEL_PLUGIN_IID FILE "info.json")
    Q_INTERFACES(fm::FaceModelPlugin)

  public:
    [[nodiscard]] bool canLoad(const std::filesystem::path& path) const override {
        return path.extension() == ".futureapi";
    }
    [[nodiscard]] std::unique_ptr<fm::FaceModel> load(
        const std::filesystem::path& /*path*/,
        const fm::ProgressCallback& /*progress*/) const override {
        return std::make_unique<fm::FaceModel>();
    }
    [[nodiscard]] std::vector<std::string> filePatterns() const override { return {"*.futureapi"}; }
};
