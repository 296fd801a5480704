// The plugin manager against the build's real plugin folder and against plugins it must
// refuse: garbage files, a truncated library, and a plugin of another API version.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "facemap/core/error.hpp"
#include "facemap/plugin/plugin_manager.hpp"

namespace {

const std::filesystem::path kBuildPlugins =
    std::filesystem::path(FACEMAP_BINARY_DIR) / "lib" / "facemap" / "plugins";
const std::filesystem::path kCandidePlugin = kBuildPlugins / "candide3.so";
const std::filesystem::path kFutureApiPlugin =
    std::filesystem::path(FACEMAP_TEST_PLUGIN_DIR) / "facemap_test_future_api_plugin.so";

const fm::PluginInfo* findPlugin(const fm::PluginManager& manager, const std::string& id) {
    for (const fm::PluginInfo& info : manager.plugins()) {
        if (info.id == id) {
            return &info;
        }
    }
    return nullptr;
}

const fm::PluginRefusal* findRefusal(const fm::PluginManager& manager,
                                     const std::filesystem::path& file) {
    for (const fm::PluginRefusal& refusal : manager.refusals()) {
        if (refusal.file == file) {
            return &refusal;
        }
    }
    return nullptr;
}

// A fresh, empty folder for one test.
std::filesystem::path freshFolder(const std::string& name) {
    // Inside this build folder, so test runs of other builds never share the files.
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "plugins" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string errorText(const std::function<void()>& body) {
    try {
        body();
    } catch (const fm::Error& error) {
        return error.what();
    }
    return "(no fm::Error)";
}

TEST(PluginManager, BuildFolderHasCandide3AndItsShippedFace) {
    fm::PluginManager manager;
    manager.loadDirectory(kBuildPlugins);
    const fm::PluginInfo* info = findPlugin(manager, "candide3");
    ASSERT_NE(info, nullptr);
    EXPECT_EQ(info->name, "CANDIDE-3");
    EXPECT_EQ(info->apiVersion, fm::kPluginApiVersion);
    EXPECT_EQ(info->kind, "face-model");
    EXPECT_FALSE(info->description.empty());
    EXPECT_FALSE(info->authors.empty());
    EXPECT_FALSE(info->version.empty());
    EXPECT_EQ(info->file, kCandidePlugin);
    EXPECT_EQ(findRefusal(manager, kCandidePlugin), nullptr);

    const auto shipped =
        std::find_if(manager.shippedFaces().begin(), manager.shippedFaces().end(),
                     [](const fm::ShippedFace& f) { return f.name == "candide3"; });
    ASSERT_NE(shipped, manager.shippedFaces().end());
    EXPECT_EQ(shipped->pluginId, "candide3");
    EXPECT_EQ(shipped->path.filename(), "candide3.wfm");
    EXPECT_TRUE(std::filesystem::is_regular_file(shipped->path)) << shipped->path;
    EXPECT_TRUE(std::filesystem::is_regular_file(shipped->regions)) << shipped->regions;

    const fm::FaceModelPlugin* plugin = manager.faceModelPlugin("candide3");
    ASSERT_NE(plugin, nullptr);
    EXPECT_TRUE(plugin->canLoad("some/face.wfm"));
    EXPECT_TRUE(plugin->canLoad("FACE.WFM"));
    EXPECT_FALSE(plugin->canLoad("face.obj"));
    EXPECT_EQ(plugin->filePatterns().front(), "*.wfm");
}

TEST(PluginManager, LoadsTheShippedCandide3FaceByName) {
    fm::PluginManager manager;
    manager.loadDirectory(kBuildPlugins);
    const fm::LoadedFace face = manager.loadFace("candide3");
    ASSERT_NE(face.model, nullptr);
    EXPECT_EQ(face.pluginId, "candide3");
    EXPECT_EQ(face.model->name, "candide3");
    EXPECT_EQ(face.model->vertexCount(), 113);
    EXPECT_EQ(face.model->neutral.triangleCount(), 184);
    EXPECT_EQ(face.model->parameterCount(), 79);
    ASSERT_TRUE(face.regions.has_value());
    EXPECT_EQ(face.regions->vertexCount, 113);
    EXPECT_EQ(face.regions->regions.size(), 6u);
    ASSERT_NE(face.regions->find("mouth"), nullptr);
    EXPECT_FALSE(face.regions->find("mouth")->vertices.empty());
}

TEST(PluginManager, LoadsAWfmFileByPathWithLabelsBesideIt) {
    fm::PluginManager manager;
    manager.loadDirectory(kBuildPlugins);
    const auto dir = freshFolder("by-path");
    const auto resources = std::filesystem::path(FACEMAP_RESOURCES) / "faces" / "candide3";
    std::filesystem::copy_file(resources / "candide3.wfm", dir / "mine.wfm");
    const fm::LoadedFace bare = manager.loadFace((dir / "mine.wfm").string());
    EXPECT_EQ(bare.pluginId, "candide3");
    EXPECT_EQ(bare.model->name, "mine");
    EXPECT_FALSE(bare.regions.has_value());

    std::filesystem::copy_file(resources / "candide3.regions.json", dir / "mine.wfm.regions.json");
    const fm::LoadedFace labelled = manager.loadFace((dir / "mine.wfm").string());
    ASSERT_TRUE(labelled.regions.has_value());
    EXPECT_EQ(labelled.regions->regions.size(), 6u);
}

TEST(PluginManager, BadWfmFileGivesTheFileAndLine) {
    fm::PluginManager manager;
    manager.loadDirectory(kBuildPlugins);
    const auto dir = freshFolder("bad-wfm");
    std::ofstream(dir / "bad.wfm") << "# VERTEX LIST:\n2\n0 0 0\n0 zero 0\n";
    try {
        (void)manager.loadFace((dir / "bad.wfm").string());
        FAIL() << "no error";
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().file, (dir / "bad.wfm").string());
        EXPECT_EQ(error.where().line, 4);
    }
}

TEST(PluginManager, GarbageLibrariesAreRefusedAndTheOthersStillLoad) {
    const auto dir = freshFolder("garbage");
    const auto garbage = dir / "garbage.so";
    std::ofstream(garbage) << "this is not a shared library\n";
    const auto empty = dir / "empty.so";
    std::ofstream{empty};
    // A real library cut short: an ELF header with nothing behind it.
    const auto truncated = dir / "truncated.so";
    {
        std::ifstream in(kCandidePlugin, std::ios::binary);
        std::string head(512, '\0');
        in.read(head.data(), static_cast<std::streamsize>(head.size()));
        std::ofstream(truncated, std::ios::binary) << head;
    }
    std::filesystem::copy_file(kCandidePlugin, dir / "candide3.so");

    fm::PluginManager manager;
    manager.loadDirectory(dir);
    for (const auto& bad : {garbage, empty, truncated}) {
        const fm::PluginRefusal* refusal = findRefusal(manager, bad);
        ASSERT_NE(refusal, nullptr) << bad;
        EXPECT_FALSE(refusal->reason.empty());
    }
    EXPECT_EQ(manager.refusals().size(), 3u);
    ASSERT_NE(findPlugin(manager, "candide3"), nullptr);
    EXPECT_EQ(manager.loadFace("candide3").model->vertexCount(), 113);

    // A file no plugin reads: the message lists the loaded plugins and names each refused file.
    const auto other = dir / "face.unknown";
    std::ofstream(other) << "?";
    const std::string message = errorText([&] { (void)manager.loadFace(other.string()); });
    EXPECT_NE(message.find("candide3"), std::string::npos) << message;
    EXPECT_NE(message.find(garbage.string()), std::string::npos) << message;
    EXPECT_NE(message.find(truncated.string()), std::string::npos) << message;
}

TEST(PluginManager, PluginOfAnotherApiVersionIsRefusedNamingBothVersions) {
    ASSERT_TRUE(std::filesystem::is_regular_file(kFutureApiPlugin)) << kFutureApiPlugin;
    fm::PluginManager manager;
    manager.loadDirectory(kFutureApiPlugin.parent_path());
    manager.loadDirectory(kBuildPlugins);
    const fm::PluginRefusal* refusal = findRefusal(manager, kFutureApiPlugin);
    ASSERT_NE(refusal, nullptr);
    EXPECT_NE(refusal->reason.find("future-api-test"), std::string::npos) << refusal->reason;
    EXPECT_NE(refusal->reason.find("API 99"), std::string::npos) << refusal->reason;
    EXPECT_NE(refusal->reason.find("API " + std::to_string(fm::kPluginApiVersion)),
              std::string::npos)
        << refusal->reason;
    EXPECT_EQ(findPlugin(manager, "future-api-test"), nullptr);
    EXPECT_NE(findPlugin(manager, "candide3"), nullptr);  // the others still load
}

TEST(PluginManager, UnknownFaceNameListsTheShippedFaces) {
    fm::PluginManager manager;
    manager.loadDirectory(kBuildPlugins);
    const std::string message = errorText([&] { (void)manager.loadFace("no-such-face"); });
    EXPECT_NE(message.find("no-such-face"), std::string::npos) << message;
    EXPECT_NE(message.find("shipped: "), std::string::npos) << message;
    EXPECT_NE(message.find("candide3"), std::string::npos) << message;
}

TEST(PluginManager, MissingFolderIsARefusalNotAnException) {
    fm::PluginManager manager;
    const auto missing = std::filesystem::temp_directory_path() / "facemap-no-such-plugins";
    EXPECT_NO_THROW(manager.loadDirectory(missing));
    ASSERT_NE(findRefusal(manager, missing), nullptr);
    EXPECT_TRUE(manager.plugins().empty());
    const std::string message = errorText([&] { (void)manager.loadFace("candide3"); });
    EXPECT_NE(message.find("are the plugins installed?"), std::string::npos) << message;
}

}  // namespace
