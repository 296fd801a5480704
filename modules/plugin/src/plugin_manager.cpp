#include "facemap/plugin/plugin_manager.hpp"

#include <QJsonArray>
#include <QJsonObject>
#include <QPluginLoader>
#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/io/documents.hpp"

namespace fm {

struct PluginManager::Loaded {
    std::unique_ptr<QPluginLoader> loader;
    PluginInfo info;
    FaceModelPlugin* faceModel = nullptr;
    RobotDriverPlugin* robotDriver = nullptr;
};

PluginManager::PluginManager() = default;

PluginManager::~PluginManager() {
    // Plugin instances are owned by their loaders; unloading is left to process exit, since
    // objects created by a plugin (deformers) may outlive the manager.
}

namespace {

std::filesystem::path executableDirectory() {
    std::error_code error;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
    return error ? std::filesystem::current_path() : exe.parent_path();
}

std::string toStd(const QString& text) { return text.toStdString(); }

std::vector<std::string> stringList(const QJsonValue& value) {
    std::vector<std::string> list;
    if (value.isArray()) {
        for (const QJsonValue& entry : value.toArray()) {
            list.push_back(toStd(entry.toString()));
        }
    } else if (value.isString()) {
        list.push_back(toStd(value.toString()));
    }
    return list;
}

bool isSharedLibrary(const std::filesystem::path& path) {
    return path.extension() == ".so" && std::filesystem::is_regular_file(path);
}

}  // namespace

std::filesystem::path PluginManager::defaultPluginDirectory() {
    return executableDirectory() / ".." / "lib" / "facemap" / "plugins";
}

std::filesystem::path PluginManager::resourceDirectory() {
    if (const char* override = std::getenv("FACEMAP_RESOURCE_DIR"); override && *override) {
        return override;
    }
    return std::filesystem::weakly_canonical(executableDirectory() / ".." / "share" / "facemap");
}

void PluginManager::loadDefaults() {
    loadDirectory(defaultPluginDirectory());
    if (const char* extra = std::getenv("FACEMAP_PLUGIN_PATH"); extra && *extra) {
        std::stringstream folders(extra);
        std::string folder;
        while (std::getline(folders, folder, ':')) {
            if (!folder.empty()) {
                loadDirectory(folder);
            }
        }
    }
}

void PluginManager::loadDirectory(const std::filesystem::path& directory) {
    std::error_code error;
    if (!std::filesystem::is_directory(directory, error)) {
        refusals_.push_back({directory, "plugin folder does not exist"});
        return;
    }
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
        if (isSharedLibrary(entry.path())) {
            files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());  // a stable order whatever the file system says
    const std::filesystem::path resources = resourceDirectory();

    for (const std::filesystem::path& file : files) {
        auto loaded = std::make_unique<Loaded>();
        loaded->loader = std::make_unique<QPluginLoader>(QString::fromStdString(file.string()));
        const QJsonObject meta = loaded->loader->metaData();
        if (meta.isEmpty()) {
            refusals_.push_back({file, "not a Qt plugin (no plugin metadata): " +
                                           toStd(loaded->loader->errorString())});
            continue;
        }
        const QJsonObject info = meta.value("MetaData").toObject();
        PluginInfo& pluginInfo = loaded->info;
        pluginInfo.file = file;
        pluginInfo.id = toStd(info.value("id").toString());
        pluginInfo.name = toStd(info.value("name").toString());
        pluginInfo.description = toStd(info.value("description").toString());
        pluginInfo.authors = stringList(info.value("authors"));
        pluginInfo.version = toStd(info.value("version").toString());
        pluginInfo.apiVersion = info.value("apiVersion").toInt(0);
        pluginInfo.kind = toStd(info.value("kind").toString());
        if (pluginInfo.id.empty() || pluginInfo.name.empty()) {
            refusals_.push_back({file, "info.json has no \"id\" or \"name\""});
            continue;
        }
        if (pluginInfo.apiVersion != kPluginApiVersion) {
            refusals_.push_back({file, "plugin '" + pluginInfo.id + "' was built for plugin API " +
                                           std::to_string(pluginInfo.apiVersion) +
                                           ", this FaceMap has API " +
                                           std::to_string(kPluginApiVersion)});
            continue;
        }
        const bool duplicate = std::any_of(infos_.begin(), infos_.end(), [&](const auto& other) {
            return other.id == pluginInfo.id;
        });
        if (duplicate) {
            refusals_.push_back({file, "a plugin with id '" + pluginInfo.id + "' is already loaded"});
            continue;
        }
        QObject* instance = loaded->loader->instance();
        if (instance == nullptr) {
            refusals_.push_back({file, "cannot load: " + toStd(loaded->loader->errorString())});
            continue;
        }
        loaded->faceModel = qobject_cast<FaceModelPlugin*>(instance);
        if (loaded->faceModel == nullptr && pluginInfo.kind == "face-model") {
            refusals_.push_back({file, "plugin '" + pluginInfo.id +
                                           "' says it is a face model but does not implement "
                                           FACEMAP_FACE_MODEL_PLUGIN_IID});
            continue;
        }
        loaded->robotDriver = qobject_cast<RobotDriverPlugin*>(instance);
        if (loaded->robotDriver == nullptr && pluginInfo.kind == "robot-driver") {
            refusals_.push_back({file, "plugin '" + pluginInfo.id +
                                           "' says it is a robot driver but does not implement "
                                           FACEMAP_ROBOT_DRIVER_PLUGIN_IID});
            continue;
        }
        if (info.contains("regions")) {
            loaded->info.regions = resources / toStd(info.value("regions").toString());
        }
        for (const QJsonValue& value : info.value("faces").toArray()) {
            const QJsonObject face = value.toObject();
            ShippedFace shipped;
            shipped.name = toStd(face.value("name").toString());
            shipped.path = resources / toStd(face.value("path").toString());
            if (face.contains("regions")) {
                shipped.regions = resources / toStd(face.value("regions").toString());
            }
            shipped.pluginId = pluginInfo.id;
            shipped_.push_back(std::move(shipped));
        }
        infos_.push_back(pluginInfo);
        loaded_.push_back(std::move(loaded));
    }
}

const FaceModelPlugin* PluginManager::faceModelPlugin(const std::string& id) const {
    for (const auto& loaded : loaded_) {
        if (loaded->info.id == id) {
            return loaded->faceModel;
        }
    }
    return nullptr;
}

const RobotDriverPlugin* PluginManager::robotDriverPlugin(const std::string& id) const {
    for (const auto& loaded : loaded_) {
        if (loaded->info.id == id) {
            return loaded->robotDriver;
        }
    }
    return nullptr;
}

std::vector<PluginInfo> PluginManager::robotDrivers() const {
    std::vector<PluginInfo> drivers;
    for (const auto& loaded : loaded_) {
        if (loaded->robotDriver != nullptr) {
            drivers.push_back(loaded->info);
        }
    }
    return drivers;
}

LoadedFace PluginManager::loadFace(const std::string& nameOrPath,
                                   const ProgressCallback& progress) const {
    LoadedFace result;
    for (const ShippedFace& shipped : shipped_) {
        if (shipped.name == nameOrPath) {
            const FaceModelPlugin* plugin = faceModelPlugin(shipped.pluginId);
            result.model = plugin->load(shipped.path, progress);
            result.model->name = shipped.name;
            result.pluginId = shipped.pluginId;
            if (!shipped.regions.empty()) {
                result.regions = io::loadRegions(shipped.regions);
            }
            return result;
        }
    }
    const std::filesystem::path path(nameOrPath);
    std::error_code error;
    if (!std::filesystem::exists(path, error)) {
        std::string known;
        for (const ShippedFace& shipped : shipped_) {
            known += (known.empty() ? "" : ", ") + shipped.name;
        }
        throw Error::inFile(nameOrPath, "no such file, and not a shipped face (shipped: " +
                        (known.empty() ? std::string("none; are the plugins installed?") : known) +
                        ")");
    }
    for (const auto& loaded : loaded_) {
        if (loaded->faceModel != nullptr && loaded->faceModel->canLoad(path)) {
            result.model = loaded->faceModel->load(path, progress);
            result.pluginId = loaded->info.id;
            std::filesystem::path labels = path;
            labels += ".regions.json";
            if (std::filesystem::is_regular_file(labels, error)) {
                result.regions = io::loadRegions(labels);
            }
            return result;
        }
    }
    std::string message = "no face-model plugin reads this file (loaded:";
    for (const PluginInfo& info : infos_) {
        message += " " + info.id;
    }
    message += ")";
    for (const PluginRefusal& refusal : refusals_) {
        message += "; refused " + refusal.file.string() + ": " + refusal.reason;
    }
    throw Error::inFile(nameOrPath, message);
}

}  // namespace fm
