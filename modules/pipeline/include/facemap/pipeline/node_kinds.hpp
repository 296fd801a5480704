#pragma once
// The node kinds of the cloning pipeline, shared by the studio and `facemap run`.
// Values on the ports: Face = fm::LoadedFace, Expressions = fm::ExpressionSet.

#include <functional>
#include <memory>

#include "facemap/pipeline/graph.hpp"

namespace fm {
class FaceModel;
class PluginManager;
struct RegionSet;
}  // namespace fm

namespace fm::pipeline {

// Every kind the product knows. Face loading goes through `plugins`; when null, one shared
// manager with the default plugin folders is loaded on first use.
[[nodiscard]] NodeRegistry standardNodeRegistry(std::shared_ptr<const PluginManager> plugins = {});

// The mapping stages (label regions ... export); part of standardNodeRegistry().
void addMappingNodeKinds(NodeRegistry& registry);
// The Robot face node (robot_node_kinds.cpp); `plugins` gives the manager when it is needed.
void addRobotNodeKinds(NodeRegistry& registry,
                       std::function<std::shared_ptr<const PluginManager>()> plugins);

// The Retarget clip node (retarget_node_kinds.cpp); part of standardNodeRegistry().
void addRetargetNodeKinds(NodeRegistry& registry);

// The kind that reads a face; its output is what faceModelOf() reads. Port values carry no
// C++ type, so viewers ask for faces only from kinds known to make them.
inline constexpr const char* loadFaceKindId = "load-face";
// The Robot face node's kind; its face output carries the same value as a Load face's.
inline constexpr const char* robotFaceKindId = "robot-face";
// SettingSpec::optionsFrom of its driver setting: the loaded robot-driver plugins.
inline constexpr const char* robotDriverOptions = "robot-drivers";

// What a load-face output carries, for viewers that show it. Throws fm::Error for a value
// of another port type.
[[nodiscard]] const FaceModel& faceModelOf(const PortValue& face);
// Its region labels, null when the face came without any.
[[nodiscard]] const RegionSet* faceRegionsOf(const PortValue& face);

}  // namespace fm::pipeline
