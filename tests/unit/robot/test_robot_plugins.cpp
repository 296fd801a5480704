// The robot-driver plugins through the plugin manager: found, typed, their labels shipped,
// bad configs refused with the field named.

#include <gtest/gtest.h>

#include <filesystem>

#include "facemap/core/error.hpp"
#include "facemap/plugin/plugin_manager.hpp"

namespace {

const std::filesystem::path kBuildPlugins =
    std::filesystem::path(FACEMAP_BINARY_DIR) / "lib" / "facemap" / "plugins";

TEST(RobotPlugins, SimRobotLoadsAsARobotDriverWithItsRegions) {
    fm::PluginManager manager;
    manager.loadDirectory(kBuildPlugins);
    const fm::RobotDriverPlugin* plugin = manager.robotDriverPlugin("sim-robot");
    ASSERT_NE(plugin, nullptr);
    EXPECT_EQ(manager.faceModelPlugin("sim-robot"), nullptr);
    EXPECT_EQ(manager.robotDriverPlugin("candide3"), nullptr);
    bool listed = false;
    for (const fm::PluginInfo& info : manager.robotDrivers()) {
        if (info.id == "sim-robot") {
            listed = true;
            EXPECT_EQ(info.kind, "robot-driver");
            EXPECT_TRUE(std::filesystem::is_regular_file(info.regions)) << info.regions;
        }
    }
    EXPECT_TRUE(listed);
    auto driver = plugin->create({{"noise", 0.0}, {"limits", {{"jaw_open", {0, 10}}}}});
    ASSERT_NE(driver, nullptr);
    EXPECT_EQ(driver->name(), "sim-robot");
    EXPECT_EQ(driver->actuators()[6].name, "jaw_open");
    EXPECT_DOUBLE_EQ(driver->actuators()[6].maximum, 10.0);
    EXPECT_FALSE(plugin->settings().empty());
}

TEST(RobotPlugins, BadConfigNamesTheField) {
    fm::PluginManager manager;
    manager.loadDirectory(kBuildPlugins);
    const fm::RobotDriverPlugin* plugin = manager.robotDriverPlugin("sim-robot");
    ASSERT_NE(plugin, nullptr);
    try {
        (void)plugin->create({{"limits", {{"nose_wiggle", {0, 1}}}}});
        FAIL();
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().field, "/limits/nose_wiggle");
        EXPECT_NE(error.message().find("no actuator named 'nose_wiggle'"), std::string::npos);
    }
    EXPECT_THROW((void)plugin->create({{"noise", "loud"}}), fm::Error);
}

}  // namespace
