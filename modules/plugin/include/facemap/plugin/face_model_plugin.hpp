#pragma once
// The face-model plugin interface. A plugin is a Qt plugin (shared library) whose metadata
// file `info.json` carries: id, name, description, authors, version, apiVersion, kind
// ("face-model"), and optionally "faces": the faces it ships, as
//   [{"name": "candide3", "path": "faces/candide3/candide3.wfm",
//     "regions": "faces/candide3/candide3.regions.json"}]
// with paths relative to the resources folder (share/facemap). Compute never touches a GUI.

#include <QtPlugin>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "facemap/core/face_model.hpp"
#include "facemap/core/progress.hpp"

namespace fm {

// Bumped on any incompatible change of the plugin interfaces; the manager refuses a plugin
// whose info.json names another version.
inline constexpr int kPluginApiVersion = 2;

class FaceModelPlugin {
public:
    virtual ~FaceModelPlugin() = default;
    // True if this plugin reads `path` (a file or a folder), judged cheaply (name, magic).
    [[nodiscard]] virtual bool canLoad(const std::filesystem::path& path) const = 0;
    // Reads the face; throws fm::Error naming the file and line or byte on bad input.
    [[nodiscard]] virtual std::unique_ptr<FaceModel> load(
        const std::filesystem::path& path, const ProgressCallback& progress = {}) const = 0;
    // File name patterns for open dialogs, e.g. {"*.wfm"}.
    [[nodiscard]] virtual std::vector<std::string> filePatterns() const = 0;
};

}  // namespace fm

#define FACEMAP_FACE_MODEL_PLUGIN_IID "org.facemap.FaceModelPlugin/1"
Q_DECLARE_INTERFACE(fm::FaceModelPlugin, FACEMAP_FACE_MODEL_PLUGIN_IID)
