// The Retarget node: a reviewed mapping applied to a whole animation clip of the source face
// (fm::retarget; issue 8). Writes the target clip as CSV and, optionally, glTF.

#include <filesystem>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/core/progress.hpp"
#include "facemap/pipeline/mapping_values.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/retarget/clip.hpp"
#include "facemap/retarget/retargeter.hpp"
#include "facemap/retarget/temporal.hpp"

namespace fm::pipeline {
namespace {

const char* const kOrigin = "node 'retarget'";

NodeKind retargetKind() {
    NodeKind kind;
    kind.id = "retarget";
    kind.title = "Retarget clip";
    kind.category = "Results";
    kind.description =
        "Applies the reviewed mapping to an animation clip of the source face (CSV, Live Link "
        "Face CSV or glTF morph weights): per region and source parameter the table's mappings "
        "are interpolated between intensities, summed within a region, combined over regions "
        "and clamped to the target's ranges. Writes the target clip as CSV and glTF, and logs "
        "its jitter and target-parameter switches.";
    kind.inputs = {
        {"review", PortType::Review}, {"source", PortType::Face}, {"target", PortType::Face}};
    kind.outputs = {};
    kind.settings = {
        {"clip", "Clip", SettingType::Path, "", {}, "Source clip: .csv, .gltf or .glb"},
        {"fps",
         "Timecode fps",
         SettingType::Number,
         60.0,
         {},
         "Frames per second of timecodes HH:MM:SS:FF",
         1.0,
         1000.0},
        {"folder",
         "Folder",
         SettingType::Path,
         "",
         {},
         "Where to write; empty: the run's output folder"},
        {"name", "File name", SettingType::String, "retargeted", {}, "Without extension"},
        {"gltf",
         "Also glTF",
         SettingType::Boolean,
         true,
         {},
         "The target face animated (.gltf; baked per frame for non-linear faces)"},
    };
    kind.compute = [](const NodeContext& context) {
        const auto& result = context.inputs.at(0)->as<MappingResult>();
        const FaceModel& source = faceModelOf(*context.inputs.at(1));
        const FaceModel& target = faceModelOf(*context.inputs.at(2));
        const std::string clipPath = context.settings.at("clip").get<std::string>();
        if (clipPath.empty()) {
            throw Error::atField(kOrigin, "clip", "choose a clip of the source face");
        }
        const std::string name = context.settings.at("name").get<std::string>();
        if (name.empty() || name.find('/') != std::string::npos) {
            throw Error::atField(kOrigin, "name", "must be a plain file name");
        }
        const auto sourceRanges = retarget::rangesOf(source);
        const auto targetRanges = retarget::rangesOf(target);
        const retarget::Retargeter retargeter(result.table, sourceRanges, targetRanges);
        retarget::CsvClipOptions csv;
        csv.framesPerSecond = context.settings.at("fps").get<double>();
        const retarget::Clip clip = retarget::readClip(clipPath, csv);
        std::vector<std::string> unmatched;
        const Eigen::MatrixXd values = retarget::channelsFor(
            clip, retargeter.sourceParameters(), retargeter.sourceNeutral(), &unmatched);
        if (unmatched.size() == clip.channels.size()) {
            throw Error::inFile(
                clipPath, "no column names a parameter of the source face '" + source.name + "'");
        }
        retarget::Clip out;
        out.channels = retargeter.targetParameters();
        out.times = clip.times;
        out.values.resize(clip.frameCount(), static_cast<Eigen::Index>(out.channels.size()));
        for (int f = 0; f < clip.frameCount(); ++f) {
            out.values.row(f) = retargeter.apply(values.row(f).transpose()).transpose();
            if (context.progress && f % 64 == 0 &&
                !context.progress(static_cast<double>(f) / clip.frameCount(), "retargeting")) {
                throw Cancelled();
            }
        }
        std::filesystem::path folder = context.settings.at("folder").get<std::string>();
        if (folder.empty()) {
            folder = context.outputDirectory.empty()
                         ? std::filesystem::path(".")
                         : std::filesystem::path(context.outputDirectory);
        }
        std::filesystem::create_directories(folder);
        const auto csvPath = folder / (name + ".csv");
        retarget::writeClipCsv(csvPath, out);
        context.log("wrote " + csvPath.string());
        if (context.settings.at("gltf").get<bool>()) {
            const auto gltfPath = folder / (name + ".gltf");
            (void)retarget::writeClipGltf(gltfPath, target, out);
            context.log("wrote " + gltfPath.string());
        }
        const retarget::TemporalQuality q = retarget::measureClip(
            retargeter, clip.times, values, out.values, sourceRanges, targetRanges);
        std::ostringstream text;
        text << clip.frameCount() << " frames, jitter source " << q.sourceJitter << " target "
             << q.targetJitter << ", " << q.switches << " target-parameter switches";
        context.log(text.str());
        if (context.publish) {
            context.publish("retarget", {{"frames", q.frames},
                                         {"sourceJitter", q.sourceJitter},
                                         {"targetJitter", q.targetJitter},
                                         {"switches", q.switches}});
        }
        return std::vector<PortValue>{};
    };
    return kind;
}

}  // namespace

void addRetargetNodeKinds(NodeRegistry& registry) {
    registry.add(retargetKind());
}

}  // namespace fm::pipeline
