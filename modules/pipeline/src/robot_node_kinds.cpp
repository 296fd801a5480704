// The Robot face node (issue 7): chooses and configures a robot-driver plugin, connects, and
// records the robot's expression set through the safety layer (fm::robot::SafeRobot). Its
// outputs stand where a Load face and an Extract node would: the recorded face with its
// labels, and the measured expressions.

#include <nlohmann/json.hpp>

#include "facemap/core/error.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/robot/recording.hpp"

namespace fm::pipeline {
namespace {

const char* const kOrigin = "node 'robot-face'";

nlohmann::json parseConfig(const std::string& text) {
    if (text.empty()) {
        return nlohmann::json::object();
    }
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& error) {
        throw Error::atField(kOrigin, "config",
                             std::string("driver config is not JSON: ") + error.what());
    }
}

NodeKind robotFaceKind(std::function<std::shared_ptr<const PluginManager>()> plugins) {
    NodeKind kind;
    kind.id = robotFaceKindId;
    kind.title = "Robot face";
    kind.category = "Faces";
    kind.description =
        "Records a robot's expressions through its driver: each single-actuator pose is "
        "commanded within the actuator limits and speeds, left to settle and measured several "
        "times (thesis 2.2.6, 5.1). Measured, never computed.";
    const robot::RecordingOptions defaults;
    kind.outputs = {{"face", PortType::Face}, {"expressions", PortType::Expressions}};
    kind.settings = {
        {"driver",
         "Driver",
         SettingType::String,
         "sim-robot",
         {},
         "The id of a robot-driver plugin (facemap plugins lists them)"},
        {"config",
         "Driver config",
         SettingType::String,
         "{}",
         {},
         "The driver's settings as a JSON object, e.g. {\"noise\": 0.05}"},
        {"labels",
         "Labels file",
         SettingType::Path,
         "",
         {},
         "A facemap.regions file; empty: the driver's shipped labels"},
        {"actuators",
         "Actuators",
         SettingType::StringList,
         nlohmann::json::array(),
         {},
         "Actuator names or globs; empty: every actuator"},
        {"intensities",
         "Intensities",
         SettingType::NumberList,
         defaults.intensities,
         {},
         "Fractions of each actuator's range; negative values: of its range below neutral"},
        {"samples",
         "Measurements per pose",
         SettingType::Integer,
         defaults.samples,
         {},
         "Measurements averaged per pose; also give the noise estimate",
         1.0,
         1000.0},
        {"noise_sigmas",
         "Noise floor (sigmas)",
         SettingType::Number,
         defaults.noiseSigmas,
         {},
         "Displacements within this many standard deviations of the measurement noise count "
         "as no movement",
         0.0,
         100.0},
    };
    kind.settings[0].optionsFrom = robotDriverOptions;
    kind.settings[0].optionSettingsKey = "config";
    kind.compute = [plugins](const NodeContext& context) {
        const std::shared_ptr<const PluginManager> manager = plugins();
        const std::string id = context.settings.at("driver").get<std::string>();
        const RobotDriverPlugin* plugin = manager->robotDriverPlugin(id);
        if (plugin == nullptr) {
            std::string known;
            for (const PluginInfo& info : manager->robotDrivers()) {
                known += (known.empty() ? "" : ", ") + info.id;
            }
            throw Error::atField(kOrigin, "driver",
                                 "no robot-driver plugin '" + id + "' (loaded: " +
                                     (known.empty() ? std::string("none") : known) + ")");
        }
        const std::unique_ptr<robot::RobotDriver> driver =
            plugin->create(parseConfig(context.settings.at("config").get<std::string>()));
        robot::SafeRobot safe(*driver);
        safe.log = context.log;
        robot::RecordingOptions options;
        options.actuators = context.settings.at("actuators").get<std::vector<std::string>>();
        options.intensities = context.settings.at("intensities").get<std::vector<double>>();
        options.samples = context.settings.at("samples").get<int>();
        options.noiseSigmas = context.settings.at("noise_sigmas").get<double>();
        context.log("recording " + id + ": " + std::to_string(safe.actuators().size()) +
                    " actuators, " + std::to_string(options.samples) + " measurements per pose");
        robot::RobotRecording recording;
        try {
            recording = robot::recordExpressions(safe, options, context.progress);
        } catch (...) {
            safe.disconnect();
            throw;
        }
        safe.disconnect();
        context.log("recorded " + std::to_string(recording.expressions.size()) +
                    " expressions in " + std::to_string(recording.poses) +
                    " poses; measurement noise " + std::to_string(recording.sampleStd) +
                    ", noise floor " + std::to_string(recording.noiseFloor));

        LoadedFace face;
        face.pluginId = id;
        const std::string labels = context.settings.at("labels").get<std::string>();
        std::filesystem::path labelsPath = labels;
        if (labels.empty()) {
            for (const PluginInfo& info : manager->robotDrivers()) {
                if (info.id == id) {
                    labelsPath = info.regions;
                }
            }
        }
        if (!labelsPath.empty()) {
            face.regions = io::loadRegions(labelsPath);
        }
        face.model = std::make_unique<FaceModel>(std::move(recording.face));
        return std::vector<PortValue>{
            PortValue::make(PortType::Face, std::move(face)),
            PortValue::make(PortType::Expressions, std::move(recording.expressions))};
    };
    return kind;
}

}  // namespace

void addRobotNodeKinds(NodeRegistry& registry,
                       std::function<std::shared_ptr<const PluginManager>()> plugins) {
    registry.add(robotFaceKind(std::move(plugins)));
}

}  // namespace fm::pipeline
