#pragma once
// What `facemap train` and `facemap experiment` share: loading a pair of faces and building a
// region's mapping problem, the training progress display, and the files of a run directory.

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_context.hpp"
#include "facemap/core/expression.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/fec/region_problem.hpp"
#include "facemap/training/checkpoint.hpp"
#include "facemap/training/pso.hpp"

namespace fm::cli {

// Two faces with their default expression sets (thesis 3.4).
struct MappingPair {
    std::string sourceArgument;  // a shipped name, or an absolute path
    std::string targetArgument;
    LoadedFace source;
    LoadedFace target;
    ExpressionSet sourceSet;
    ExpressionSet targetSet;
};

// A face argument as it should be recorded: shipped names stay names (even where a file of
// that name exists, as PluginManager::loadFace decides), files become absolute so that a run
// can be resumed from another working directory.
[[nodiscard]] std::string recordedFaceArgument(const PluginManager& plugins,
                                               const std::string& argument);

[[nodiscard]] MappingPair loadMappingPair(CliContext& context, const std::string& source,
                                          const std::string& target);

// Throws fm::Error listing the face's regions when it has none of that name.
[[nodiscard]] fec::RegionProblem makeRegionProblem(const MappingPair& pair,
                                                   const std::string& region,
                                                   const fec::MappingOptions& options = {});

// The `problem` object of a checkpoint: faces, region, the mapping options that matter.
[[nodiscard]] nlohmann::json problemDescription(const MappingPair& pair, const std::string& region,
                                                const fec::MappingOptions& options);

// One iteration line per call (when not a terminal) or a bar redrawn in place (terminal).
class TrainingProgress {
  public:
    // `every`: when not a terminal, print at most one line per this interval (the last
    // iteration always); zero prints every iteration.
    explicit TrainingProgress(std::string label,
                              std::chrono::milliseconds every = std::chrono::milliseconds(0));
    void update(const training::TrainingState& state);
    // Ends the bar's line on a terminal.
    void finish();

  private:
    std::string label_;
    bool terminal_;
    std::chrono::milliseconds every_;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point lastPrint_{};
    int firstIteration_ = -1;
    bool open_ = false;
};

// Ctrl-C asks a training to stop after the current iteration, so its checkpoint is complete.
void installInterruptHandler();
[[nodiscard]] bool interruptRequested();

// The files of a run directory.
struct RunDirectory {
    std::filesystem::path root;
    [[nodiscard]] std::filesystem::path checkpoint() const { return root / "checkpoint.json"; }
    [[nodiscard]] std::filesystem::path history() const { return root / "history.csv"; }
    // facemap.mapping-parameters: what `facemap map --params` reads.
    [[nodiscard]] std::filesystem::path best() const { return root / "best-parameters.json"; }
    // facemap.mapping-table (fec's writer), and its CSV export.
    [[nodiscard]] std::filesystem::path table() const { return root / "mapping-table.json"; }
    [[nodiscard]] std::filesystem::path tableCsv() const { return root / "mapping-table.csv"; }
    // facemap.training-result: how the run went (stop reason, each swarm's best, the parts).
    [[nodiscard]] std::filesystem::path result() const { return root / "training-result.json"; }
};

inline const io::DocumentType kTrainingResultDocument{"facemap.training-result", 1};

// training-result.json: the best swarm's best position, its full evaluation, each swarm's
// best, the options and why the run stopped.
[[nodiscard]] nlohmann::json trainingResultJson(const training::TrainingState& state,
                                                const nlohmann::json& problem,
                                                const fec::RegionProblem& mapping,
                                                training::StopReason reason);
// The mapping table of one or more regions, each mapped with its own parameters, and the
// whole-face table that combines them (fec's MappingTable).
struct RegionResult {
    const fec::RegionProblem* problem = nullptr;
    std::vector<double> position;  // 32 values
};
[[nodiscard]] fec::MappingTable mappingTable(const MappingPair& pair,
                                             const std::vector<RegionResult>& regions,
                                             const fec::MappingOptions& options);

// Checkpoint and CSV, written after every iteration.
void writeIterationFiles(const RunDirectory& run, const training::Checkpoint& checkpoint);
// Best parameters, mapping table and training result, written when a run stops.
void writeFinalFiles(const RunDirectory& run, const MappingPair& pair,
                     const training::TrainingState& state, const nlohmann::json& problem,
                     const fec::RegionProblem& mapping, const fec::MappingOptions& options,
                     training::StopReason reason);

}  // namespace fm::cli
