#include "training_support.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/files.hpp"

namespace fm::cli {

std::string recordedFaceArgument(const PluginManager& plugins, const std::string& argument) {
    // Shipped names win over files of the same name, as in PluginManager::loadFace.
    for (const ShippedFace& shipped : plugins.shippedFaces()) {
        if (shipped.name == argument) {
            return argument;
        }
    }
    std::error_code error;
    if (std::filesystem::exists(argument, error)) {
        return std::filesystem::absolute(argument).lexically_normal().string();
    }
    return argument;
}

MappingPair loadMappingPair(CliContext& context, const std::string& source,
                            const std::string& target) {
    MappingPair pair;
    pair.sourceArgument = recordedFaceArgument(context.plugins(), source);
    pair.targetArgument = recordedFaceArgument(context.plugins(), target);
    pair.source = context.plugins().loadFace(pair.sourceArgument);
    pair.target = context.plugins().loadFace(pair.targetArgument);
    pair.sourceSet = extractExpressions(*pair.source.model, {});
    pair.targetSet = extractExpressions(*pair.target.model, {});
    return pair;
}

namespace {
const Region& findRegion(const LoadedFace& face, const std::string& region) {
    const std::string name = face.model->name;
    if (!face.regions) {
        throw Error("face '" + name + "' has no region labels (shipped or <file>.regions.json)");
    }
    if (const Region* found = face.regions->find(region)) {
        return *found;
    }
    std::string names;
    for (const Region& r : face.regions->regions) {
        names += (names.empty() ? "" : ", ") + r.name;
    }
    throw Error("face '" + name + "' has no region '" + region + "' (it has: " + names + ")");
}
}  // namespace

fec::RegionProblem makeRegionProblem(const MappingPair& pair, const std::string& region,
                                     const fec::MappingOptions& options) {
    return fec::RegionProblem(pair.sourceSet, findRegion(pair.source, region), pair.targetSet,
                              findRegion(pair.target, region), options);
}

nlohmann::json problemDescription(const MappingPair& pair, const std::string& region,
                                  const fec::MappingOptions& options) {
    return {{"kind", "region-mapping"},
            {"source", pair.sourceArgument},
            {"target", pair.targetArgument},
            {"region", region},
            {"sourceExpressions", pair.sourceSet.size()},
            {"targetExpressions", pair.targetSet.size()},
            {"criterion", std::string(fec::toString(options.criterionFor(region)))},
            {"mapping", fec::optionsToJson(options)}};
}

// ---------------------------------------------------------------------------------------------

TrainingProgress::TrainingProgress(std::string label, std::chrono::milliseconds every)
    : label_(std::move(label)),
      terminal_(::isatty(STDERR_FILENO) == 1),
      every_(every),
      start_(std::chrono::steady_clock::now()) {}

void TrainingProgress::update(const training::TrainingState& state) {
    const auto now = std::chrono::steady_clock::now();
    if (firstIteration_ < 0) {
        firstIteration_ = state.iteration - 1;  // a resumed run counts its own speed
    }
    const int limit = state.options.iterations;
    const bool last = state.iteration >= limit;
    if (!last && now - lastPrint_ < (terminal_ ? std::chrono::milliseconds(100) : every_)) {
        return;
    }
    lastPrint_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const std::int64_t runs = static_cast<std::int64_t>(state.iteration - firstIteration_) *
                              state.options.particles * state.options.swarms;
    const double rate = seconds > 0.0 ? static_cast<double>(runs) / seconds : 0.0;
    const training::IterationRecord& record = state.history.back();
    double best = record.swarmBest.front();
    for (double value : record.swarmBest) {
        best = std::min(best, value);
    }
    std::ostringstream line;
    line << std::fixed;
    if (terminal_) {
        constexpr int kWidth = 24;
        const int filled = std::min(kWidth, kWidth * state.iteration / std::max(1, limit));
        line << '\r' << label_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
             << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] "
             << state.iteration << "/" << limit << "  median " << std::setprecision(4)
             << record.median << "  best " << best << "  " << std::setprecision(0) << rate
             << " runs/s\x1b[K";
        std::cerr << line.str() << std::flush;
        open_ = true;
    } else {
        line << label_ << ": iteration " << state.iteration << "/" << limit << " median "
             << std::setprecision(6) << record.median << " best " << best << " ("
             << std::setprecision(0) << rate << " runs/s)\n";
        std::cerr << line.str() << std::flush;
    }
}

void TrainingProgress::finish() {
    if (open_) {
        std::cerr << "\n";
        open_ = false;
    }
}

namespace {
std::atomic<bool> interrupted{false};
extern "C" void onInterrupt(int /*signal*/) {
    interrupted.store(true);
}
}  // namespace

void installInterruptHandler() {
    interrupted.store(false);
    std::signal(SIGINT, onInterrupt);
    std::signal(SIGTERM, onInterrupt);
}

bool interruptRequested() {
    return interrupted.load();
}

// ---------------------------------------------------------------------------------------------

nlohmann::json trainingResultJson(const training::TrainingState& state,
                                  const nlohmann::json& problem, const fec::RegionProblem& mapping,
                                  training::StopReason reason) {
    using training::exactNumber;
    const int bestSwarm = state.bestSwarm();
    if (bestSwarm < 0) {
        throw Error("the run has not evaluated any particle yet");
    }
    const training::Swarm& best = state.swarms[static_cast<std::size_t>(bestSwarm)];
    const fec::RegionEvaluation evaluation = mapping.evaluate(best.bestPosition);
    nlohmann::json position = nlohmann::json::array();
    for (double value : best.bestPosition) {
        position.push_back(exactNumber(value));
    }
    nlohmann::json swarms = nlohmann::json::array();
    for (const training::Swarm& swarm : state.swarms) {
        nlohmann::json swarmPosition = nlohmann::json::array();
        for (double value : swarm.bestPosition) {
            swarmPosition.push_back(exactNumber(value));
        }
        swarms.push_back(
            {{"bestFitness", exactNumber(swarm.bestFitness)}, {"bestPosition", swarmPosition}});
    }
    const training::IterationRecord& last = state.history.back();
    return {
        {"problem", problem},
        {"options",
         {{"variant", std::string(training::toString(state.options.variant))},
          {"particles", state.options.particles},
          {"swarms", state.options.swarms},
          {"iterations", state.options.iterations},
          {"seed", state.options.seed},
          {"targetFitness", state.options.targetFitness ? exactNumber(*state.options.targetFitness)
                                                        : nlohmann::json(nullptr)}}},
        {"stopReason", std::string(training::toString(reason))},
        {"iterationsRun", state.iteration},
        {"mappingRunsPerSwarm", last.mappingRunsPerSwarm},
        {"mappingRunsTotal", last.mappingRunsTotal},
        {"medianBestFitness", exactNumber(last.median)},
        {"bestSwarm", bestSwarm},
        {"bestFitness", exactNumber(best.bestFitness)},
        {"position", position},
        {"parameters",
         fec::parametersToJson(fec::MappingParameters::fromPosition(best.bestPosition))},
        {"evaluation", fec::fitnessPartsToJson(evaluation.parts)},
        {"swarms", swarms}};
}

fec::MappingTable mappingTable(const MappingPair& pair, const std::vector<RegionResult>& regions,
                               const fec::MappingOptions& options) {
    fec::MappingTable table;
    table.sourceFace = pair.source.model->name;
    table.targetFace = pair.target.model->name;
    table.sourceParameters = pair.sourceSet.parameterNames;
    table.targetParameters = pair.targetSet.parameterNames;
    table.options = options;
    for (const RegionResult& region : regions) {
        const fec::MappingParameters parameters =
            fec::MappingParameters::fromPosition(region.position);
        table.regions.push_back(fec::describeRegion(*region.problem, parameters,
                                                    region.problem->evaluate(region.position)));
    }
    table.combined = fec::combineRegions(table.regions, table.targetParameters);
    return table;
}

void writeIterationFiles(const RunDirectory& run, const training::Checkpoint& checkpoint) {
    training::saveCheckpoint(run.checkpoint(), checkpoint);
    io::writeFileAtomically(run.history(), training::historyCsv(checkpoint.state));
}

void writeFinalFiles(const RunDirectory& run, const MappingPair& pair,
                     const training::TrainingState& state, const nlohmann::json& problem,
                     const fec::RegionProblem& mapping, const fec::MappingOptions& options,
                     training::StopReason reason) {
    const training::Swarm& best = state.swarms[static_cast<std::size_t>(state.bestSwarm())];
    fec::saveMappingParameters(run.best(), fec::MappingParameters::fromPosition(best.bestPosition));
    const fec::MappingTable table = mappingTable(pair, {{&mapping, best.bestPosition}}, options);
    fec::saveMappingTable(run.table(), table);
    fec::saveMappingTableCsv(run.tableCsv(), table);
    io::writeJsonDocument(run.result(), kTrainingResultDocument,
                          trainingResultJson(state, problem, mapping, reason));
}

}  // namespace fm::cli
