// The mapping stages as node kinds: label regions, static analysis, PSO training, dynamic
// analysis, review and export (thesis Fig. 7 and 13; ALGORITHM.md §3-§7).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/pipeline/export_report.hpp"
#include "facemap/pipeline/mapping_values.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/training/mapping_objective.hpp"
#include "facemap/training/pso.hpp"

namespace fm::pipeline {
namespace {

const std::vector<std::string> kDefaultRegions{"mouth", "jaw", "left_eyebrow", "right_eyebrow"};

std::string nodeOrigin(const char* kind) { return std::string("node '") + kind + "'"; }

NodeKind labelRegionsKind() {
    NodeKind kind;
    kind.id = "label-regions";
    kind.title = "Label regions";
    kind.category = "Faces";
    kind.description =
        "The face's region labels (thesis 3.3): its shipped labels, or a labels file.";
    kind.inputs = {{"face", PortType::Face}};
    kind.outputs = {{"regions", PortType::Regions}};
    kind.settings = {{"labels", "Labels file", SettingType::Path, "", {},
                      "A facemap.regions JSON file; empty: the face's own labels"}};
    kind.compute = [](const NodeContext& context) {
        const FaceModel& face = faceModelOf(*context.inputs.at(0));
        const std::string file = context.settings.at("labels").get<std::string>();
        RegionSet regions;
        if (!file.empty()) {
            regions = io::loadRegions(file);
        } else if (const RegionSet* shipped = faceRegionsOf(*context.inputs.at(0))) {
            regions = *shipped;
        } else {
            throw Error::atField(nodeOrigin("label-regions"), "labels",
                                 "face '" + face.name +
                                     "' has no labels of its own: choose a labels file");
        }
        if (regions.vertexCount != 0 && regions.vertexCount != face.vertexCount()) {
            throw Error::inFile(file.empty() ? face.name : file,
                                "labels were made for a face of " +
                                    std::to_string(regions.vertexCount) + " vertices, '" +
                                    face.name + "' has " + std::to_string(face.vertexCount()));
        }
        context.log("regions of " + face.name + ": " + std::to_string(regions.regions.size()));
        return std::vector<PortValue>{PortValue::make(PortType::Regions, std::move(regions))};
    };
    return kind;
}

fec::MappingOptions optionsFromSettings(const nlohmann::json& settings) {
    fec::MappingOptions options;
    options.distanceNormalisation = fec::distanceNormalisationFromString(
        settings.at("distance_normalisation").get<std::string>(), "distance_normalisation");
    options.fitMapFailed = fec::failedMappingCostFromString(
        settings.at("fit_map_failed").get<std::string>(), "fit_map_failed");
    options.regionCriteria["mouth"] = fec::rejectionCriterionFromString(
        settings.at("mouth_criterion").get<std::string>(), "mouth_criterion");
    options.otherRegionsCriterion = fec::rejectionCriterionFromString(
        settings.at("other_criterion").get<std::string>(), "other_criterion");
    options.angleThreshold = settings.at("angle_threshold").get<double>();
    if (settings.contains("added_movement")) {  // absent in projects written before it existed
        options.addedMovement = fec::addedMovementFromString(
            settings.at("added_movement").get<std::string>(), "added_movement");
    }
    options.validate();
    return options;
}

NodeKind staticAnalysisKind() {
    NodeKind kind;
    kind.id = "static-analysis";
    kind.title = "Static analysis";
    kind.category = "Mapping";
    kind.description =
        "Per region: active vertices, fuzzy memberships of every vertex in every expression, "
        "everything a mapping run reuses (ALGORITHM.md §1-§3).";
    kind.inputs = {{"source expressions", PortType::Expressions},
                   {"source regions", PortType::Regions},
                   {"target expressions", PortType::Expressions},
                   {"target regions", PortType::Regions}};
    kind.outputs = {{"analysis", PortType::Analysis}};
    kind.settings = {
        {"regions", "Regions", SettingType::StringList, kDefaultRegions, {},
         "The regions to map; each must be labelled on both faces"},
        {"distance_normalisation", "Distance normalisation", SettingType::Choice, "vertex",
         {"vertex", "region"}, "Movement distance relative to the vertex's or the region's largest"},
        {"mouth_criterion", "Mouth rejection", SettingType::Choice, "neutral",
         {"neutral", "angle"}, "Rejection criterion of the mouth region"},
        {"other_criterion", "Other regions' rejection", SettingType::Choice, "angle",
         {"neutral", "angle"}, "Rejection criterion of every other region"},
        {"angle_threshold", "Angle threshold", SettingType::Number, 0.5, {},
         "theta_A of the angle criterion", 0.0, 10.0},
        {"fit_map_failed", "Failed mappings in fit_map", SettingType::Choice, "neutral",
         {"neutral", "skip"}, "neutral: a failure costs its full movement; skip: the thesis's literal reading"},
        {"added_movement", "Added movement (angle)", SettingType::Choice, "target-adds",
         {"target-adds", "literal"},
         "target-adds: movement the target has and the source not (ALGORITHM.md's words); "
         "literal: max(0, -ERR) as its formula is printed"},
    };
    kind.compute = [](const NodeContext& context) {
        const auto& sourceSet = context.inputs.at(0)->as<ExpressionSet>();
        const auto& sourceRegions = context.inputs.at(1)->as<RegionSet>();
        const auto& targetSet = context.inputs.at(2)->as<ExpressionSet>();
        const auto& targetRegions = context.inputs.at(3)->as<RegionSet>();
        Analysis analysis;
        analysis.sourceFace = sourceSet.faceName;
        analysis.targetFace = targetSet.faceName;
        analysis.sourceParameters = sourceSet.parameterNames;
        analysis.targetParameters = targetSet.parameterNames;
        analysis.options = optionsFromSettings(context.settings);
        const auto names = context.settings.at("regions").get<std::vector<std::string>>();
        if (names.empty()) {
            throw Error::atField(nodeOrigin("static-analysis"), "regions", "choose a region");
        }
        for (std::size_t r = 0; r < names.size(); ++r) {
            const Region* source = sourceRegions.find(names[r]);
            const Region* target = targetRegions.find(names[r]);
            if (source == nullptr || target == nullptr) {
                throw Error::atField(nodeOrigin("static-analysis"), "regions",
                                     "region '" + names[r] + "' is not labelled on " +
                                         (source == nullptr ? sourceSet.faceName
                                                            : targetSet.faceName));
            }
            analysis.problems.emplace_back(sourceSet, *source, targetSet, *target,
                                           analysis.options);
            if (!context.progress(static_cast<double>(r + 1) / static_cast<double>(names.size()),
                                  names[r])) {
                throw Cancelled{};
            }
        }
        return std::vector<PortValue>{PortValue::make(PortType::Analysis, std::move(analysis))};
    };
    return kind;
}

NodeKind manualParametersKind() {
    NodeKind kind;
    kind.id = "manual-parameters";
    kind.title = "Manual parameters";
    kind.category = "Mapping";
    kind.description =
        "The documented default parameter set for every region, or a parameters file "
        "(facemap.mapping-parameters or a mapping table).";
    kind.inputs = {{"analysis", PortType::Analysis}};
    kind.outputs = {{"parameters", PortType::Parameters}};
    kind.settings = {{"file", "Parameters file", SettingType::Path, "", {},
                      "Empty: the manual defaults of the mapping engine"}};
    kind.compute = [](const NodeContext& context) {
        const auto& analysis = context.inputs.at(0)->as<Analysis>();
        const std::string file = context.settings.at("file").get<std::string>();
        TrainedParameters parameters;
        parameters.origin = file.empty() ? "manual defaults" : file;
        for (const fec::RegionProblem& problem : analysis.problems) {
            parameters.regions[problem.regionName()] =
                file.empty() ? fec::MappingParameters::manualDefaults()
                             : fec::loadMappingParameters(file, problem.regionName());
        }
        return std::vector<PortValue>{
            PortValue::make(PortType::Parameters, std::move(parameters))};
    };
    return kind;
}

NodeKind trainingKind() {
    NodeKind kind;
    kind.id = "pso-training";
    kind.title = "PSO training";
    kind.category = "Mapping";
    kind.description =
        "Particle swarm optimisation of the 32 controlled parameters per region "
        "(ALGORITHM.md §7); the best swarm's best position wins.";
    kind.inputs = {{"analysis", PortType::Analysis}};
    kind.outputs = {{"parameters", PortType::Parameters}};
    const training::TrainingOptions defaults;
    kind.settings = {
        {"variant", "PSO", SettingType::Choice, "constrained", {"constrained", "original"},
         "Constrained by random inversion of velocity (Fig. 21) or the original (Fig. 18)"},
        {"particles", "Particles", SettingType::Integer, 10, {}, "Particles per swarm", 1, 100000},
        {"iterations", "Iterations", SettingType::Integer, 30, {}, "Iteration limit", 1, 1000000},
        {"swarms", "Swarms", SettingType::Integer, 3, {}, "Independent swarms", 1, 1000},
        {"seed", "Seed", SettingType::Integer, 1, {}, "Same seed, same result", 0, 2147483647.0},
        {"threads", "Threads", SettingType::Integer, 0, {}, "0: every core", 0, 1024},
    };
    kind.compute = [](const NodeContext& context) {
        const auto& analysis = context.inputs.at(0)->as<Analysis>();
        training::TrainingOptions options;
        options.variant = training::parsePsoVariant(context.settings.at("variant").get<std::string>());
        options.particles = context.settings.at("particles").get<int>();
        options.iterations = context.settings.at("iterations").get<int>();
        options.swarms = context.settings.at("swarms").get<int>();
        options.seed = context.settings.at("seed").get<std::uint64_t>();
        options.validate();
        TrainedParameters result;
        std::ostringstream origin;
        origin << training::toString(options.variant) << " PSO, " << options.swarms << " x "
               << options.particles << " particles x " << options.iterations
               << " iterations, seed " << options.seed;
        result.origin = origin.str();
        const double regionCount = static_cast<double>(analysis.problems.size());
        for (std::size_t r = 0; r < analysis.problems.size(); ++r) {
            const fec::RegionProblem& problem = analysis.problems[r];
            const training::RegionMappingObjective objective(problem);
            training::SwarmTrainer trainer(objective, options);
            trainer.setThreads(context.settings.at("threads").get<int>());
            TrainingHistory& history = result.history[problem.regionName()];
            const auto observer = [&](const training::TrainingState& state) {
                const training::IterationRecord& record = state.history.back();
                history.iterations.push_back(static_cast<double>(record.iteration));
                history.best.push_back(
                    *std::min_element(record.swarmBest.begin(), record.swarmBest.end()));
                history.median.push_back(record.median);
                context.publish("training", {{"region", problem.regionName()},
                                             {"iteration", record.iteration},
                                             {"swarmBest", record.swarmBest},
                                             {"median", record.median}});
            };
            const auto progress = [&](double fraction, std::string_view) {
                return context.progress((static_cast<double>(r) + fraction) / regionCount,
                                        problem.regionName());
            };
            if (trainer.run(observer, progress) == training::StopReason::Cancelled) {
                throw Cancelled{};
            }
            const training::TrainingState& state = trainer.state();
            const training::Swarm& best = state.swarms.at(static_cast<std::size_t>(state.bestSwarm()));
            result.regions[problem.regionName()] = fec::MappingParameters::fromPosition(best.bestPosition);
            result.bestFitness[problem.regionName()] = best.bestFitness;
            context.log(problem.regionName() + ": best fitness " + std::to_string(best.bestFitness));
        }
        return std::vector<PortValue>{PortValue::make(PortType::Parameters, std::move(result))};
    };
    return kind;
}

NodeKind dynamicAnalysisKind() {
    NodeKind kind;
    kind.id = "dynamic-analysis";
    kind.title = "Dynamic analysis";
    kind.category = "Mapping";
    kind.description =
        "Maps every source expression of every region with the given parameters, reflexive "
        "mapping and fitness (ALGORITHM.md §4, §6), and combines the regions.";
    kind.inputs = {{"analysis", PortType::Analysis}, {"parameters", PortType::Parameters}};
    kind.optionalInputs = {false, true};
    kind.outputs = {{"mapping", PortType::Mapping}};
    kind.compute = [](const NodeContext& context) {
        const auto& analysis = context.inputs.at(0)->as<Analysis>();
        const TrainedParameters* trained =
            context.inputs.at(1) ? &context.inputs.at(1)->as<TrainedParameters>() : nullptr;
        MappingResult result;
        fec::MappingTable& table = result.table;
        table.sourceFace = analysis.sourceFace;
        table.targetFace = analysis.targetFace;
        table.sourceParameters = analysis.sourceParameters;
        table.targetParameters = analysis.targetParameters;
        table.options = analysis.options;
        for (const fec::RegionProblem& problem : analysis.problems) {
            fec::MappingParameters parameters = fec::MappingParameters::manualDefaults();
            if (trained != nullptr) {
                const auto found = trained->regions.find(problem.regionName());
                if (found == trained->regions.end()) {
                    throw Error::atField(nodeOrigin("dynamic-analysis"), "parameters",
                                         "no parameters for region '" + problem.regionName() + "'");
                }
                parameters = found->second;
            }
            const auto position = parameters.position();
            const fec::RegionEvaluation evaluation = problem.evaluate(position);
            table.regions.push_back(fec::describeRegion(problem, parameters, evaluation));
            const fec::FitnessParts& parts = evaluation.parts;
            context.log(problem.regionName() + ": fitness " + std::to_string(parts.fitness) +
                        ", restored " + std::to_string(parts.nRestored) + " of " +
                        std::to_string(parts.m1) + ", unique " + std::to_string(parts.m2) +
                        " of " + std::to_string(parts.nEb));
        }
        table.combined = fec::combineRegions(table.regions, table.targetParameters);
        return std::vector<PortValue>{PortValue::make(PortType::Mapping, std::move(result))};
    };
    return kind;
}

// One line of the Review node's `overrides` (syntax in mapping_values.hpp) applied to the
// combined row of its source label.
void applyOverride(fec::MappingTable& table, const std::string& line, std::size_t index) {
    const std::string field = "overrides/" + std::to_string(index);
    Override entry = parseOverride(line, nodeOrigin("review"), field);
    auto row = std::find_if(
        table.combined.begin(), table.combined.end(),
        [&](const fec::CombinedMapping& m) { return m.source.label == entry.label; });
    if (row == table.combined.end()) {
        throw Error::atField(nodeOrigin("review"), field,
                             "no source expression '" + entry.label + "' in the combined table");
    }
    for (const auto& [name, value] : entry.values) {
        if (std::find(table.targetParameters.begin(), table.targetParameters.end(), name) ==
            table.targetParameters.end()) {
            throw Error::atField(nodeOrigin("review"), field,
                                 "'" + name + "' is not a parameter of the target face");
        }
    }
    row->target = std::move(entry.values);
    row->regions = {"override"};
}

NodeKind reviewKind() {
    NodeKind kind;
    kind.id = "review";
    kind.title = "Review";
    kind.category = "Results";
    kind.description =
        "The supervisor's view: the lookup tables side by side, with overrides of the "
        "combined table that Export uses.";
    kind.inputs = {{"mapping", PortType::Mapping}};
    kind.outputs = {{"review", PortType::Review}};
    kind.settings = {{"overrides", "Overrides", SettingType::StringList, nlohmann::json::array(),
                      {}, "Lines 'source label -> parameter=value, ...' replacing a combined row"}};
    kind.compute = [](const NodeContext& context) {
        MappingResult result = context.inputs.at(0)->as<MappingResult>();
        const auto overrides = context.settings.at("overrides").get<std::vector<std::string>>();
        for (std::size_t i = 0; i < overrides.size(); ++i) {
            applyOverride(result.table, overrides[i], i);
        }
        result.overrides = overrides;
        return std::vector<PortValue>{PortValue::make(PortType::Review, std::move(result))};
    };
    return kind;
}

NodeKind exportKind() {
    NodeKind kind;
    kind.id = "export";
    kind.title = "Export";
    kind.category = "Results";
    kind.description =
        "Writes the reviewed lookup table as JSON and CSV (atomically) and, with Report on, "
        "report.html with the fitness charts, the tables and a PNG of every mapping pair.";
    kind.inputs = {{"review", PortType::Review}};
    kind.outputs = {};
    kind.settings = {
        {"folder", "Folder", SettingType::Path, "", {},
         "Where to write; empty: the run's output folder"},
        {"name", "File name", SettingType::String, "mapping", {}, "Without extension"},
        {"csv", "Also CSV", SettingType::Boolean, true, {}, ""},
        {"report", "Report", SettingType::Boolean, true, {},
         "report.html, fitness charts and pairs/REGION-NNN.png beside the table"},
    };
    kind.compute = [](const NodeContext& context) {
        const auto& result = context.inputs.at(0)->as<MappingResult>();
        std::filesystem::path folder = context.settings.at("folder").get<std::string>();
        if (folder.empty()) {
            folder = context.outputDirectory.empty() ? std::filesystem::path(".")
                                                     : std::filesystem::path(context.outputDirectory);
        }
        std::filesystem::create_directories(folder);
        const std::string name = context.settings.at("name").get<std::string>();
        if (name.empty() || name.find('/') != std::string::npos) {
            throw Error::atField(nodeOrigin("export"), "name", "must be a plain file name");
        }
        const auto json = folder / (name + ".json");
        fec::saveMappingTable(json, result.table);
        context.log("wrote " + json.string());
        if (context.settings.at("csv").get<bool>()) {
            const auto csv = folder / (name + ".csv");
            fec::saveMappingTableCsv(csv, result.table);
            context.log("wrote " + csv.string());
        }
        // Projects written before the setting existed get the report too.
        const bool report =
            !context.settings.contains("report") || context.settings.at("report").get<bool>();
        if (report) {
            const ExportReportWriter writer = exportReportWriter();
            if (!writer) {
                context.log("no report: this program has no renderer for the pair images");
            } else {
                const ExportReportRequest request{result,           folder, name, context.node,
                                                  context.upstream, context.progress,
                                                  context.log};
                const std::filesystem::path page = writer(request);
                context.log("wrote " + page.string());
            }
        }
        return std::vector<PortValue>{};
    };
    return kind;
}

}  // namespace

void addMappingNodeKinds(NodeRegistry& registry) {
    registry.add(labelRegionsKind());
    registry.add(staticAnalysisKind());
    registry.add(manualParametersKind());
    registry.add(trainingKind());
    registry.add(dynamicAnalysisKind());
    registry.add(reviewKind());
    registry.add(exportKind());
}

}  // namespace fm::pipeline
