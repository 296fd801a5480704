#include "facemap/pipeline/node_kinds.hpp"

#include <mutex>

#include "facemap/core/error.hpp"
#include "facemap/core/expression.hpp"
#include "facemap/plugin/plugin_manager.hpp"

namespace fm::pipeline {
namespace {

// Loading plugins reads every plugin file: done once, and only when a face is first needed.
std::shared_ptr<const PluginManager> defaultPlugins() {
    static std::once_flag once;
    static std::shared_ptr<PluginManager> plugins;
    std::call_once(once, [] {
        plugins = std::make_shared<PluginManager>();
        plugins->loadDefaults();
    });
    return plugins;
}

NodeKind loadFaceKind(std::shared_ptr<const PluginManager> plugins) {
    NodeKind kind;
    kind.id = loadFaceKindId;
    kind.title = "Load face";
    kind.category = "Faces";
    kind.description =
        "Reads a face model through its plugin: a shipped face name "
        "(candide3) or a face file.";
    kind.outputs = {{"face", PortType::Face}};
    kind.settings = {{"face",
                      "Face",
                      SettingType::String,
                      "candide3",
                      {},
                      "A shipped face name or the path of a face file"}};
    kind.compute = [plugins](const NodeContext& context) {
        const std::shared_ptr<const PluginManager> manager = plugins ? plugins : defaultPlugins();
        LoadedFace loaded =
            manager->loadFace(context.settings.at("face").get<std::string>(), context.progress);
        context.log("loaded " + loaded.model->name + " (" +
                    std::to_string(loaded.model->vertexCount()) + " vertices, " +
                    std::to_string(loaded.model->parameterCount()) + " parameters)");
        return std::vector<PortValue>{PortValue::make(PortType::Face, std::move(loaded))};
    };
    return kind;
}

NodeKind extractKind() {
    NodeKind kind;
    kind.id = "extract";
    kind.title = "Extract expressions";
    kind.category = "Expressions";
    kind.description = "One expression per chosen parameter and intensity (thesis 3.4).";
    kind.inputs = {{"face", PortType::Face}};
    kind.outputs = {{"expressions", PortType::Expressions}};
    const ExtractionOptions defaults;
    kind.settings = {
        {"parameters",
         "Parameters",
         SettingType::StringList,
         nlohmann::json::array(),
         {},
         "Parameter names or globs (AUV*); empty: every expressive parameter"},
        {"intensities",
         "Intensities",
         SettingType::NumberList,
         defaults.intensities,
         {},
         "Fractions of each parameter's range; negative values: of its negative side"}};
    kind.compute = [](const NodeContext& context) {
        const auto& face = context.inputs.at(0)->as<LoadedFace>();
        ExtractionOptions options;
        options.parameters = context.settings.at("parameters").get<std::vector<std::string>>();
        options.intensities = context.settings.at("intensities").get<std::vector<double>>();
        if (options.intensities.empty()) {
            throw Error::atField("extract", "intensities", "needs at least one intensity");
        }
        ExpressionSet set = extractExpressions(*face.model, options, context.progress);
        context.log("extracted " + std::to_string(set.size()) + " expressions of " + set.faceName);
        return std::vector<PortValue>{PortValue::make(PortType::Expressions, std::move(set))};
    };
    return kind;
}

}  // namespace

const FaceModel& faceModelOf(const PortValue& face) {
    if (face.type != PortType::Face || !face.data) {
        throw Error("expected a face, got " + toString(face.type));
    }
    return *face.as<LoadedFace>().model;
}

const RegionSet* faceRegionsOf(const PortValue& face) {
    if (face.type != PortType::Face || !face.data) {
        throw Error("expected a face, got " + toString(face.type));
    }
    const auto& regions = face.as<LoadedFace>().regions;
    return regions ? &*regions : nullptr;
}

NodeRegistry standardNodeRegistry(std::shared_ptr<const PluginManager> plugins) {
    NodeRegistry registry;
    registry.add(loadFaceKind(plugins));
    registry.add(extractKind());
    addMappingNodeKinds(registry);
    addRetargetNodeKinds(registry);
    addRobotNodeKinds(registry, [plugins] { return plugins ? plugins : defaultPlugins(); });
    return registry;
}

}  // namespace fm::pipeline
