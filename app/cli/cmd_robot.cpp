// facemap robot record|play: robot faces through their driver plugins and the safety layer.
//   facemap robot record --driver sim-robot [--config JSON] -o set.json
//   facemap robot record --driver serial-servo --config '{..., "tracker": "tcp://HOST:PORT"}' ...
//   facemap robot play TABLE.json --driver sim-robot [--expression LABEL ...] [--hold S]

#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/robot/playback.hpp"
#include "facemap/robot/recording.hpp"

namespace fm::cli {
namespace {

struct DriverOptions {
    std::string driver = "sim-robot";
    std::string config = "{}";
};

void addDriverOptions(CLI::App* command, DriverOptions& options) {
    command->add_option("--driver", options.driver, "Robot-driver plugin id (facemap plugins)")
        ->capture_default_str();
    command
        ->add_option("--config", options.config,
                     "The driver's settings as JSON, e.g. '{\"noise\": 0.05}'")
        ->capture_default_str();
}

std::unique_ptr<robot::RobotDriver> makeDriver(CliContext& context, const DriverOptions& options) {
    const RobotDriverPlugin* plugin = context.plugins().robotDriverPlugin(options.driver);
    if (plugin == nullptr) {
        std::string known;
        for (const PluginInfo& info : context.plugins().robotDrivers()) {
            known += (known.empty() ? "" : ", ") + info.id;
        }
        throw Error::atField("--driver", "--driver",
                             "no robot-driver plugin '" + options.driver +
                                 "' (loaded: " + (known.empty() ? "none" : known) + ")");
    }
    nlohmann::json config;
    try {
        config = nlohmann::json::parse(options.config);
    } catch (const nlohmann::json::parse_error& error) {
        throw Error::atField("--config", "--config", std::string("not JSON: ") + error.what());
    }
    return plugin->create(config);
}

std::string describe(const robot::SafeRobot& robot, const Eigen::VectorXd& pose) {
    std::ostringstream text;
    const auto& actuators = robot.actuators();
    bool first = true;
    for (std::size_t i = 0; i < actuators.size(); ++i) {
        const double value = pose[static_cast<Eigen::Index>(i)];
        if (value != actuators[i].neutral) {
            text << (first ? "" : " ") << actuators[i].name << "=" << value;
            first = false;
        }
    }
    return first ? "neutral" : text.str();
}

}  // namespace

void addRobotCommand(CLI::App& app, CliContext& context) {
    auto* robotCommand =
        app.add_subcommand("robot", "Robot faces: record expressions, play mapped ones");
    robotCommand->require_subcommand(1);

    auto recordOptions = std::make_shared<DriverOptions>();
    auto recordOutput = std::make_shared<std::string>();
    auto recording = std::make_shared<robot::RecordingOptions>();
    auto* record = robotCommand->add_subcommand(
        "record", "Record the robot's expression set: command, settle, measure, average");
    addDriverOptions(record, *recordOptions);
    record->add_option("-o,--output", *recordOutput, "The facemap.expression-set file")->required();
    record->add_option("--samples", recording->samples, "Measurements averaged per pose")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    record->add_option("--actuators", recording->actuators, "Actuator names or globs");
    record
        ->add_option("--settle-timeout", recording->settle.timeout,
                     "With an external marker tracker: seconds to wait for still markers")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    record->callback([&context, recordOptions, recordOutput, recording] {
        context.run([&] {
            auto driver = makeDriver(context, *recordOptions);
            robot::SafeRobot safe(*driver);
            safe.log = [](const std::string& line) { std::cerr << line << "\n"; };
            const robot::RobotRecording result = robot::recordExpressions(safe, *recording);
            safe.disconnect();
            io::saveExpressionSet(*recordOutput, result.expressions);
            std::cout << "recorded " << result.expressions.size() << " expressions of "
                      << result.face.name << " in " << result.poses << " poses ("
                      << result.face.vertexCount() << " markers); measurement noise "
                      << result.sampleStd << ", noise floor " << result.noiseFloor << "\n";
            if (!result.tracker.empty()) {
                std::cout << "markers from marker tracker " << result.tracker << "; waited "
                          << std::fixed << std::setprecision(1) << result.settleSeconds
                          << " s in all for them to stop moving\n";
            }
            std::cout << "wrote " << *recordOutput << "\n";
        });
    });

    struct PlayOptions {
        DriverOptions driver;
        std::string table;
        std::vector<std::string> expressions;
        double hold = 0.5;
    };
    auto play = std::make_shared<PlayOptions>();
    auto* playCommand = robotCommand->add_subcommand(
        "play", "Play mapped expressions of a lookup table on the robot, within its limits");
    addDriverOptions(playCommand, play->driver);
    playCommand->add_option("TABLE", play->table, "A facemap.mapping-table file")->required();
    playCommand->add_option("-e,--expression", play->expressions,
                            "Source expression labels to play in this order (AUV11_jaw_drop@0.5); "
                            "default: the whole combined table");
    playCommand->add_option("--hold", play->hold, "Seconds to hold each pose")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    playCommand->callback([&context, play] {
        context.run([&] {
            const fec::MappingTable table = fec::loadMappingTable(play->table);
            std::vector<const fec::CombinedMapping*> sequence;
            if (play->expressions.empty()) {
                for (const fec::CombinedMapping& entry : table.combined) {
                    sequence.push_back(&entry);
                }
            }
            for (const std::string& label : play->expressions) {
                const fec::CombinedMapping* found = nullptr;
                for (const fec::CombinedMapping& entry : table.combined) {
                    if (entry.source.label == label) {
                        found = &entry;
                    }
                }
                if (found == nullptr) {
                    throw Error::atField(play->table, "combined",
                                         "no mapping for source expression '" + label + "'");
                }
                sequence.push_back(found);
            }
            auto driver = makeDriver(context, play->driver);
            robot::SafeRobot safe(*driver);
            safe.log = [](const std::string& line) { std::cerr << line << "\n"; };
            safe.connect();
            int clampedSteps = 0;
            for (const fec::CombinedMapping* entry : sequence) {
                const robot::PlaybackStep step =
                    robot::playPose(safe, entry->source.label, entry->target, play->hold);
                std::cout << step.label << " -> " << describe(safe, step.commanded) << "; reached "
                          << describe(safe, step.reached);
                if (!step.clamped.empty()) {
                    ++clampedSteps;
                    std::cout << "; clamped to the limits:";
                    for (const std::string& name : step.clamped) {
                        std::cout << " " << name;
                    }
                }
                std::cout << "\n";
            }
            safe.moveTo(safe.neutral());
            safe.disconnect();
            std::cout << "played " << sequence.size() << " expressions on " << play->driver.driver
                      << " (" << clampedSteps << " clamped), back at neutral\n";
        });
    });
}

}  // namespace fm::cli
