// facemap retarget MAPPING CLIP -o OUT [-o OUT ...] [--source-face F] [--target-face F]
//                  [--fps N] [--report R.json]
// Applies a trained mapping table to a whole animation (a CSV or glTF morph-weight clip of the
// source face) and writes the target clip: .csv (one column per target parameter) and/or
// .gltf (the target face animated; see fm::retarget::writeClipGltf). Prints the temporal
// quality (jitter, switches) of the result.

#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/json_document.hpp"
#include "facemap/retarget/clip.hpp"
#include "facemap/retarget/retargeter.hpp"
#include "facemap/retarget/temporal.hpp"

namespace fm::cli {
namespace {

std::string lowerExtension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return e;
}

}  // namespace

void addRetargetCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "retarget", "Retarget an animation clip of the source face with a trained mapping table");
    struct Options {
        std::string mapping;
        std::string clip;
        std::vector<std::string> outputs;
        std::string sourceFace;
        std::string targetFace;
        double fps = 60.0;
        std::string report;
    };
    auto o = std::make_shared<Options>();
    command->add_option("MAPPING", o->mapping, "facemap.mapping-table (facemap map/train -o)")
        ->required();
    command
        ->add_option("CLIP", o->clip,
                     "Source clip: CSV (time column + one column per source parameter; Live "
                     "Link Face CSV works as it is) or glTF/GLB with a morph-weight animation")
        ->required();
    command
        ->add_option("-o,--output", o->outputs,
                     "Target clip: .csv and/or .gltf (repeat -o for both)")
        ->required();
    command->add_option("--source-face", o->sourceFace,
                        "Source face (name or file) for neutrals; default: the table's");
    command->add_option("--target-face", o->targetFace,
                        "Target face (name or file) for ranges and glTF; default: the table's");
    command->add_option("--fps", o->fps, "Frames per second of timecodes HH:MM:SS:FF")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    command->add_option("--report", o->report, "Write the temporal quality as JSON");
    command->footer(
        "Rule: per region and source parameter, the table's mappings are interpolated "
        "linearly between intensities (0 at neutral), summed within a region, regions combined "
        "as the mean of their non-zero values (ALGORITHM.md 4), clamped to the target's ranges.");
    command->callback([&context, o] {
        context.run([&] {
            for (const std::string& out : o->outputs) {
                const std::string e = lowerExtension(out);
                if (e != ".csv" && e != ".gltf") {
                    throw Error::atField("command line", "-o",
                                         "'" + out + "': the output must end in .csv or .gltf");
                }
            }
            const fec::MappingTable table = fec::loadMappingTable(o->mapping);
            const LoadedFace source = context.plugins().loadFace(
                o->sourceFace.empty() ? table.sourceFace : o->sourceFace);
            const LoadedFace target = context.plugins().loadFace(
                o->targetFace.empty() ? table.targetFace : o->targetFace);
            const auto sourceRanges = retarget::rangesOf(*source.model);
            const auto targetRanges = retarget::rangesOf(*target.model);
            const retarget::Retargeter retargeter(table, sourceRanges, targetRanges);

            retarget::CsvClipOptions csv;
            csv.framesPerSecond = o->fps;
            const retarget::Clip clip = retarget::readClip(o->clip, csv);
            std::vector<std::string> unmatched;
            const Eigen::MatrixXd sourceValues = retarget::channelsFor(
                clip, retargeter.sourceParameters(), retargeter.sourceNeutral(), &unmatched);
            const int matched = static_cast<int>(clip.channels.size() - unmatched.size());
            if (matched == 0) {
                throw Error::inFile(o->clip,
                                    "no column names a source parameter of the "
                                    "mapping (" +
                                        table.sourceFace + ")");
            }
            retarget::Clip result;
            result.channels = retargeter.targetParameters();
            result.times = clip.times;
            result.values.resize(clip.frameCount(),
                                 static_cast<Eigen::Index>(result.channels.size()));
            for (int f = 0; f < clip.frameCount(); ++f) {
                result.values.row(f) =
                    retargeter.apply(sourceValues.row(f).transpose()).transpose();
            }
            const retarget::TemporalQuality q = retarget::measureClip(
                retargeter, clip.times, sourceValues, result.values, sourceRanges, targetRanges);

            std::cout << std::setprecision(6);
            std::cout << "clip " << o->clip << ": " << clip.frameCount() << " frames, "
                      << q.duration << " s, " << matched << " of " << clip.channels.size()
                      << " channels are source parameters of " << table.sourceFace << "\n";
            if (!unmatched.empty()) {
                std::cout << "  ignored channels (" << unmatched.size() << "):";
                for (std::size_t i = 0; i < unmatched.size() && i < 12; ++i) {
                    std::cout << (i == 0 ? " " : ", ") << unmatched[i];
                }
                std::cout << (unmatched.size() > 12 ? ", ..." : "") << "\n";
            }
            std::cout << "  jitter (RMS 2nd difference / range): source " << q.sourceJitter
                      << ", target " << q.targetJitter << "\n";
            std::cout << "  switches of target parameter: " << q.switches << " ("
                      << q.switchesPerSecond << " per s); table: " << q.tableSwitches << " of "
                      << q.tableSegments << " neighbouring intensity pairs switch\n";
            for (const std::string& out : o->outputs) {
                if (lowerExtension(out) == ".csv") {
                    retarget::writeClipCsv(out, result);
                    std::cout << "wrote " << out << " (" << result.channels.size()
                              << " target parameters of " << table.targetFace << ")\n";
                } else {
                    const retarget::GltfClipInfo info =
                        retarget::writeClipGltf(out, *target.model, result);
                    std::cout << "wrote " << out << " (" << info.morphTargets
                              << (info.baked ? " baked per-frame morph targets: "
                                             : " morph targets, one per parameter: ")
                              << target.model->name << ")\n";
                }
            }
            if (!o->report.empty()) {
                nlohmann::json report{{"clip", o->clip},
                                      {"mapping", o->mapping},
                                      {"frames", q.frames},
                                      {"duration", q.duration},
                                      {"sourceJitter", q.sourceJitter},
                                      {"targetJitter", q.targetJitter},
                                      {"switches", q.switches},
                                      {"switchesPerSecond", q.switchesPerSecond},
                                      {"tableSwitches", q.tableSwitches},
                                      {"tableSegments", q.tableSegments},
                                      {"ignoredChannels", unmatched}};
                io::writeJsonDocument(o->report, {"facemap.retarget-report", 1}, report);
            }
        });
    });
}

}  // namespace fm::cli
