#pragma once
// Finds, checks and loads plugins; resolves face names and paths to a plugin.
// A plugin that is broken, of another API version or not a FaceMap plugin is refused with a
// message naming its file, and the others still load.

#include <QObject>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "facemap/core/face_model.hpp"
#include "facemap/core/region.hpp"
#include "facemap/plugin/face_model_plugin.hpp"
#include "facemap/plugin/robot_driver_plugin.hpp"

class QPluginLoader;

namespace fm {

struct PluginInfo {
    std::string id;
    std::string name;
    std::string description;
    std::vector<std::string> authors;
    std::string version;
    int apiVersion = 0;
    std::string kind;  // "face-model", "robot-driver"
    std::filesystem::path file;
    std::filesystem::path regions;  // robot drivers: their shipped labels (absolute), or empty
};

struct ShippedFace {
    std::string name;
    std::filesystem::path path;     // absolute
    std::filesystem::path regions;  // absolute, empty if none
    std::string pluginId;
};

struct PluginRefusal {
    std::filesystem::path file;
    std::string reason;
};

// A loaded face with the labels that were found for it (shipped or beside the file).
struct LoadedFace {
    std::unique_ptr<FaceModel> model;
    std::optional<RegionSet> regions;
    std::string pluginId;
};

class PluginManager {
public:
    PluginManager();
    ~PluginManager();
    PluginManager(const PluginManager&) = delete;
    PluginManager& operator=(const PluginManager&) = delete;

    // The folders next to the running executable: <exe>/../lib/facemap/plugins and
    // <exe>/../share/facemap. FACEMAP_PLUGIN_PATH (colon-separated) adds plugin folders.
    static std::filesystem::path defaultPluginDirectory();
    static std::filesystem::path resourceDirectory();

    // Loads every plugin in `directory`; refusals are collected, never thrown.
    void loadDirectory(const std::filesystem::path& directory);
    // loadDirectory(defaultPluginDirectory()) plus FACEMAP_PLUGIN_PATH.
    void loadDefaults();

    [[nodiscard]] const std::vector<PluginInfo>& plugins() const { return infos_; }
    [[nodiscard]] const std::vector<PluginRefusal>& refusals() const { return refusals_; }
    [[nodiscard]] const std::vector<ShippedFace>& shippedFaces() const { return shipped_; }
    [[nodiscard]] const FaceModelPlugin* faceModelPlugin(const std::string& id) const;
    // Null when no loaded plugin of that id is a robot driver.
    [[nodiscard]] const RobotDriverPlugin* robotDriverPlugin(const std::string& id) const;
    // The loaded robot-driver plugins' infos.
    [[nodiscard]] std::vector<PluginInfo> robotDrivers() const;

    // `nameOrPath` is a shipped face name ("candide3") or a file/folder a plugin reads.
    // Throws fm::Error if no plugin reads it (listing the plugins and refusals) or the file is
    // bad. Regions: the shipped labels, or `<file>.regions.json` beside the file if present.
    [[nodiscard]] LoadedFace loadFace(const std::string& nameOrPath,
                                      const ProgressCallback& progress = {}) const;

private:
    struct Loaded;
    std::vector<std::unique_ptr<Loaded>> loaded_;
    std::vector<PluginInfo> infos_;
    std::vector<PluginRefusal> refusals_;
    std::vector<ShippedFace> shipped_;
};

}  // namespace fm
