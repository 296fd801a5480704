// The waters plugin as the studio and the CLI use it: through the plugin manager.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "facemap/plugin/plugin_manager.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kPlugins = fs::path(FACEMAP_BINARY_DIR) / "lib" / "facemap" / "plugins";
const fs::path kFaceFolder = fs::path(FACEMAP_RESOURCES) / "faces" / "waters";

TEST(WatersPlugin, LoadsAndShipsTheFaceWithItsLabels) {
    fm::PluginManager manager;
    manager.loadDirectory(kPlugins);
    const fm::FaceModelPlugin* plugin = manager.faceModelPlugin("waters");
    ASSERT_NE(plugin, nullptr);
    const auto info = std::find_if(manager.plugins().begin(), manager.plugins().end(),
                                   [](const fm::PluginInfo& p) { return p.id == "waters"; });
    ASSERT_NE(info, manager.plugins().end());
    EXPECT_EQ(info->kind, "face-model");
    EXPECT_EQ(info->apiVersion, fm::kPluginApiVersion);
    EXPECT_FALSE(info->authors.empty());

    const fm::LoadedFace face = manager.loadFace("waters");
    EXPECT_EQ(face.pluginId, "waters");
    EXPECT_EQ(face.model->vertexCount(), 478);
    EXPECT_EQ(face.model->parameterCount(), 19);
    ASSERT_TRUE(face.regions.has_value());
    EXPECT_EQ(face.regions->regions.size(), 6u);
}

TEST(WatersPlugin, ReadsAFolderWithFacelineOrTheFacelineItself) {
    fm::PluginManager manager;
    manager.loadDirectory(kPlugins);
    const fm::FaceModelPlugin* plugin = manager.faceModelPlugin("waters");
    ASSERT_NE(plugin, nullptr);
    EXPECT_TRUE(plugin->canLoad(kFaceFolder));
    EXPECT_TRUE(plugin->canLoad(kFaceFolder / "faceline.dat"));
    EXPECT_FALSE(plugin->canLoad(kFaceFolder / "muscle.dat"));
    EXPECT_FALSE(plugin->canLoad(kFaceFolder / "nothing-here"));
    const fs::path empty = fs::temp_directory_path() / "facemap-waters-plugin-empty";
    fs::create_directories(empty);
    EXPECT_FALSE(plugin->canLoad(empty));
    fs::remove_all(empty);

    const auto model = plugin->load(kFaceFolder / "faceline.dat", {});
    EXPECT_EQ(model->neutral.triangleCount(), 876);
    // By path the manager finds the plugin from canLoad.
    EXPECT_EQ(manager.loadFace(kFaceFolder.string()).pluginId, "waters");
}

}  // namespace
