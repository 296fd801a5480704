#pragma once
// The supervisor's view of a mapping (thesis Figs. 33-34, Appendix 2), without a GUI: per
// region the pairs that mapped and the expressions that did not, the per-vertex error on the
// source face, overrides of the combined lookup table as the Review node stores them, two
// runs side by side, and where in a pipeline the pieces of a review come from.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "facemap/core/expression.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/core/region.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/mapping_values.hpp"

namespace fm::review {

struct RegionPairs {
    std::string region;
    std::vector<fec::MappingPair> mapped;            // forward pairs with a target, list order
    std::vector<bool> restored;                      // per mapped pair: g(f(ea)) == ea
    std::vector<fec::ExpressionRef> failed;          // source expressions with no target
    std::vector<fec::ExpressionRef> failedBackward;  // target expressions with no source
};
[[nodiscard]] std::vector<RegionPairs> regionPairs(const fec::MappingTable& table);

// "AUV10 0.50" for a single-parameter expression, else "a 0.30, b 0.20"; "neutral" if empty.
[[nodiscard]] std::string describeExpression(const fec::ExpressionRef& expression);
[[nodiscard]] std::string describeValues(const std::vector<std::pair<std::string, double>>& values);

// Per source vertex, the engine's reconstruction error (fit_map's per-vertex term) of the
// region whose active vertex it is, at the parameters the table records; the mean where
// regions share a vertex; NaN for vertices no mapped region uses.
[[nodiscard]] Eigen::VectorXd sourceVertexErrors(const pipeline::Analysis& analysis,
                                                 const fec::MappingTable& table, int vertexCount);

// Overrides of combined rows, in the Review node's syntax (pipeline/mapping_values.hpp).
using pipeline::formatOverride;
using pipeline::Override;
using pipeline::overrideLabel;
// Reads the right side of "label -> p=v, ..." from a table cell's text.
// Throws fm::Error (field "overrides/<label>") for an item that is not name=number.
[[nodiscard]] Override parseOverrideValues(const std::string& label, const std::string& text);
// `lines` with the line of the same label replaced (or appended when there was none).
[[nodiscard]] std::vector<std::string> withOverride(std::vector<std::string> lines,
                                                    const Override& entry);
[[nodiscard]] std::vector<std::string> withoutOverride(std::vector<std::string> lines,
                                                       const std::string& label);

// Two runs region by region (union of regions, first run's order, then the second's).
struct RunComparison {
    std::string region;
    std::optional<fec::FitnessParts> first;
    std::optional<fec::FitnessParts> second;
};
[[nodiscard]] std::vector<RunComparison> compareRuns(const fec::MappingTable& first,
                                                     const fec::MappingTable& second);

// Two runs' pair grids side by side: per region one row per source expression of either run
// (the first run's forward order, then any only the second lists), with each run's target.
struct PairComparisonRow {
    fec::ExpressionRef source;
    bool inFirst = false;  // the run lists this source expression for the region
    bool inSecond = false;
    std::optional<fec::ExpressionRef> first;  // the run's target; empty: failed or not listed
    std::optional<fec::ExpressionRef> second;
    bool differs = false;  // listed by one run only, failed in one only, or other targets
};
struct RegionPairComparison {
    std::string region;
    std::optional<fec::FitnessParts> first;  // empty: the run did not map the region
    std::optional<fec::FitnessParts> second;
    std::vector<PairComparisonRow> rows;
    [[nodiscard]] int differing() const;
};
// Regions as compareRuns orders them.
[[nodiscard]] std::vector<RegionPairComparison> comparePairs(const fec::MappingTable& first,
                                                             const fec::MappingTable& second);
// The mapping table of a second run: the file itself, or a run's output folder holding one
// (mapping.json, else the only *.json that is a mapping table). Throws fm::Error naming it.
[[nodiscard]] std::filesystem::path comparisonTableFile(const std::filesystem::path& fileOrFolder);
// Same expression: same label and the same non-zero parameter values.
[[nodiscard]] bool sameExpression(const fec::ExpressionRef& a, const fec::ExpressionRef& b);

// What a review needs, found upstream of a Review node in an evaluated pipeline.
struct ReviewSources {
    pipeline::NodeId reviewNode = 0;
    std::optional<pipeline::PortValue> result;  // MappingResult (after overrides)
    std::optional<pipeline::PortValue> analysis;
    std::optional<pipeline::PortValue> sourceFace;  // load-face outputs
    std::optional<pipeline::PortValue> targetFace;
    std::optional<pipeline::PortValue> sourceSet;  // ExpressionSet
    std::optional<pipeline::PortValue> targetSet;
    std::optional<pipeline::PortValue> sourceLabels;  // RegionSet (Label regions outputs)
    std::optional<pipeline::PortValue> targetLabels;
    std::optional<pipeline::PortValue> parameters;  // TrainedParameters, when connected

    [[nodiscard]] bool ready() const { return result.has_value(); }
    [[nodiscard]] const pipeline::MappingResult& mapping() const;
    [[nodiscard]] const pipeline::Analysis* analysisValue() const;
    [[nodiscard]] const FaceModel* sourceModel() const;
    [[nodiscard]] const FaceModel* targetModel() const;
    [[nodiscard]] const RegionSet* sourceRegions() const;
    [[nodiscard]] const RegionSet* targetRegions() const;
    [[nodiscard]] const ExpressionSet* sourceExpressions() const;
    [[nodiscard]] const ExpressionSet* targetExpressions() const;
};
// The first node of `kind` in topological order, 0 if none.
[[nodiscard]] pipeline::NodeId findNodeOfKind(const pipeline::Graph& graph,
                                              const std::string& kind);
// Empty `result` when the Review node has not run (or failed).
[[nodiscard]] ReviewSources collectReviewSources(const pipeline::Graph& graph,
                                                 const pipeline::Evaluator& evaluator,
                                                 pipeline::NodeId reviewNode);
// The same through any view of a pipeline (an Export node's upstream while it runs).
[[nodiscard]] ReviewSources collectReviewSources(const pipeline::PipelineView& view,
                                                 pipeline::NodeId reviewNode);

}  // namespace fm::review

namespace fm::review {

// The fitness over iterations of each trained region, from the PSO node's "training" events
// ({"region", "iteration", "swarmBest": [per swarm], "median"}).
struct TrainingCurve {
    std::vector<double> iterations;
    std::vector<double> best;  // the best swarm's best so far
    std::vector<double> median;
};
using TrainingCurves = std::vector<std::pair<std::string, TrainingCurve>>;  // event order
// Throws fm::Error naming the field when an event lacks one.
void addTrainingEvent(TrainingCurves& curves, const nlohmann::json& event);
// The curves the PSO node kept in its output (empty without a trained parameters input).
[[nodiscard]] TrainingCurves trainingCurvesOf(const ReviewSources& sources);

}  // namespace fm::review
