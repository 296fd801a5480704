// The blendshape-rig plugin as the studio and the CLI see it: loaded by the plugin manager
// from the build tree, with its shipped face and labels.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "facemap/core/error.hpp"
#include "facemap/plugin/plugin_manager.hpp"

namespace {

fm::PluginManager& manager() {
    static fm::PluginManager* plugins = [] {
        auto* loaded = new fm::PluginManager;  // lives as long as the process, like the CLI's
        loaded->loadDirectory(std::filesystem::path(FACEMAP_BINARY_DIR) / "lib/facemap/plugins");
        return loaded;
    }();
    return *plugins;
}

const fm::FaceModelPlugin& rig() {
    const fm::FaceModelPlugin* plugin = manager().faceModelPlugin("blendshape-rig");
    if (plugin == nullptr) {
        std::string reasons;
        for (const auto& refusal : manager().refusals()) {
            reasons += refusal.file.string() + ": " + refusal.reason + "; ";
        }
        throw std::runtime_error("blendshape-rig not loaded: " + reasons);
    }
    return *plugin;
}

}  // namespace

TEST(BlendshapeRigPlugin, InfoJsonDescribesItAndItsFace) {
    (void)rig();
    const auto& infos = manager().plugins();
    const auto info = std::find_if(infos.begin(), infos.end(),
                                   [](const auto& i) { return i.id == "blendshape-rig"; });
    ASSERT_NE(info, infos.end());
    EXPECT_EQ(info->apiVersion, fm::kPluginApiVersion);
    EXPECT_EQ(info->kind, "face-model");
    EXPECT_FALSE(info->name.empty());
    EXPECT_FALSE(info->authors.empty());
    const auto& faces = manager().shippedFaces();
    const auto face =
        std::find_if(faces.begin(), faces.end(), [](const auto& f) { return f.name == "arkit52"; });
    ASSERT_NE(face, faces.end());
    EXPECT_EQ(face->pluginId, "blendshape-rig");
    EXPECT_TRUE(std::filesystem::is_regular_file(face->path)) << face->path;
    EXPECT_TRUE(std::filesystem::is_regular_file(face->regions)) << face->regions;
}

TEST(BlendshapeRigPlugin, CanLoadJudgesByNameAndFolder) {
    const fm::FaceModelPlugin& plugin = rig();
    EXPECT_TRUE(plugin.canLoad("head.glb"));
    EXPECT_TRUE(plugin.canLoad("head.GLTF"));
    EXPECT_TRUE(plugin.canLoad("rig.fmrig"));
    EXPECT_TRUE(plugin.canLoad(std::filesystem::path(FACEMAP_TEST_DATA) / "objset"));
    EXPECT_FALSE(plugin.canLoad(std::filesystem::path(FACEMAP_TEST_DATA)));
    EXPECT_FALSE(plugin.canLoad("candide3.wfm"));
    EXPECT_FALSE(plugin.canLoad("neutral.obj"));
}

TEST(BlendshapeRigPlugin, ShippedFaceLoadsWithItsLabels) {
    (void)rig();
    const fm::LoadedFace face = manager().loadFace("arkit52");
    ASSERT_NE(face.model, nullptr);
    EXPECT_EQ(face.pluginId, "blendshape-rig");
    EXPECT_EQ(face.model->name, "arkit52");
    EXPECT_EQ(face.model->vertexCount(), 5215);
    EXPECT_EQ(face.model->parameterCount(), 52);
    ASSERT_TRUE(face.regions.has_value());
    EXPECT_EQ(face.regions->vertexCount, 5215);
    EXPECT_EQ(face.regions->regions.size(), 6u);
}

TEST(BlendshapeRigPlugin, ObjSetFolderLoadsThroughTheManager) {
    (void)rig();
    const fm::LoadedFace face =
        manager().loadFace((std::filesystem::path(FACEMAP_TEST_DATA) / "objset").string());
    EXPECT_EQ(face.pluginId, "blendshape-rig");
    EXPECT_EQ(face.model->vertexCount(), 4);
    EXPECT_EQ(face.model->parameterCount(), 2);
}
