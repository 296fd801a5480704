#pragma once
// One plugin manager with the build's plugins loaded, shared by the tests of a program (loading
// the plugins once keeps the programs quick).

#include <memory>

#include "facemap/plugin/plugin_manager.hpp"

namespace fm::test {

inline std::shared_ptr<PluginManager> sharedPlugins() {
    static const std::shared_ptr<PluginManager> manager = [] {
        auto loaded = std::make_shared<PluginManager>();
        loaded->loadDefaults();
        return loaded;
    }();
    return manager;
}

}  // namespace fm::test
