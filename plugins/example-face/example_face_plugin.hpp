#pragma once
// The plugin template. A face-model plugin is three things:
//  1. a QObject that implements fm::FaceModelPlugin (facemap/plugin/face_model_plugin.hpp),
//  2. Q_PLUGIN_METADATA naming the interface id and the plugin's info.json, whose
//     "apiVersion" must equal fm::kPluginApiVersion or the plugin manager refuses it,
//  3. a MODULE library built with facemap_plugin() from FaceMap's CMake package.
// The plugin reads files; it never touches a GUI, and it reports bad input as fm::Error with
// the file and line so `facemap` and the studio can say where the problem is.

#include <QObject>

#include "facemap/plugin/face_model_plugin.hpp"

namespace example {

// Reads .exface files, a small line-based format (one record per line, '#' comments):
//   name <short id>
//   v <x> <y> <z>                              a vertex (ids count from 0)
//   f <a> <b> <c>                              a triangle
//   p <name> <min> <max> <neutral>             a parameter
//   d <parameter> <vertex> <dx> <dy> <dz>      offset of a vertex at parameter value 1
class ExampleFacePlugin final : public QObject, public fm::FaceModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID FACEMAP_FACE_MODEL_PLUGIN_IID FILE "info.json")
    Q_INTERFACES(fm::FaceModelPlugin)

  public:
    [[nodiscard]] bool canLoad(const std::filesystem::path& path) const override;
    [[nodiscard]] std::unique_ptr<fm::FaceModel> load(
        const std::filesystem::path& path, const fm::ProgressCallback& progress) const override;
    [[nodiscard]] std::vector<std::string> filePatterns() const override;
};

}  // namespace example
