#include "facemap/review/review_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/pipeline/node_kinds.hpp"

namespace fm::review {
namespace {

std::string trim(const std::string& text) {
    const auto first = text.find_first_not_of(" \t");
    const auto last = text.find_last_not_of(" \t");
    return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
}

std::string fixed2(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.2f", value);
    return buffer;
}

}  // namespace

std::vector<RegionPairs> regionPairs(const fec::MappingTable& table) {
    std::vector<RegionPairs> result;
    for (const fec::RegionMapping& region : table.regions) {
        RegionPairs pairs;
        pairs.region = region.region;
        for (const fec::MappingPair& pair : region.forward) {
            if (!pair.target) {
                pairs.failed.push_back(pair.source);
                continue;
            }
            const auto back = std::find_if(
                region.backward.begin(), region.backward.end(), [&](const fec::MappingPair& b) {
                    return b.source.expression == pair.target->expression;
                });
            pairs.restored.push_back(back != region.backward.end() && back->target &&
                                     back->target->expression == pair.source.expression);
            pairs.mapped.push_back(pair);
        }
        for (const fec::MappingPair& pair : region.backward) {
            if (!pair.target) {
                pairs.failedBackward.push_back(pair.source);
            }
        }
        result.push_back(std::move(pairs));
    }
    return result;
}

std::string describeValues(const std::vector<std::pair<std::string, double>>& values) {
    if (values.empty()) {
        return "neutral";
    }
    std::string text;
    for (const auto& [name, value] : values) {
        text += (text.empty() ? "" : ", ") + name + " " + fixed2(value);
    }
    return text;
}

std::string describeExpression(const fec::ExpressionRef& expression) {
    if (!expression.parameter.empty()) {
        return expression.parameter + " " + fixed2(expression.intensity);
    }
    return describeValues(expression.values);
}

Eigen::VectorXd sourceVertexErrors(const pipeline::Analysis& analysis,
                                   const fec::MappingTable& table, int vertexCount) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(vertexCount);
    Eigen::VectorXi count = Eigen::VectorXi::Zero(vertexCount);
    for (const fec::RegionMapping& region : table.regions) {
        const auto problem = std::find_if(
            analysis.problems.begin(), analysis.problems.end(),
            [&](const fec::RegionProblem& p) { return p.regionName() == region.region; });
        if (problem == analysis.problems.end()) {
            continue;
        }
        const auto position = region.parameters.position();
        const fec::RegionEvaluation evaluation = problem->evaluate(position);
        const std::vector<int>& active = problem->source().activeVertices;
        for (std::size_t i = 0; i < active.size() && i < evaluation.vertexError.size(); ++i) {
            const int vertex = active[i];
            if (vertex < 0 || vertex >= vertexCount) {
                throw Error::atField(
                    "review", "regions/" + region.region,
                    "vertex " + std::to_string(vertex) + " is not on the source face");
            }
            sum[vertex] += evaluation.vertexError[i];
            ++count[vertex];
        }
    }
    Eigen::VectorXd errors(vertexCount);
    for (int v = 0; v < vertexCount; ++v) {
        errors[v] = count[v] > 0 ? sum[v] / count[v] : std::numeric_limits<double>::quiet_NaN();
    }
    return errors;
}

Override parseOverrideValues(const std::string& label, const std::string& text) {
    Override result;
    result.label = trim(label);
    result.values = pipeline::parseOverrideValues(text, "review", "overrides/" + result.label);
    return result;
}

std::vector<std::string> withOverride(std::vector<std::string> lines, const Override& entry) {
    const std::string line = formatOverride(entry);
    for (std::string& existing : lines) {
        if (overrideLabel(existing) == entry.label) {
            existing = line;
            return lines;
        }
    }
    lines.push_back(line);
    return lines;
}

std::vector<std::string> withoutOverride(std::vector<std::string> lines, const std::string& label) {
    std::erase_if(lines, [&](const std::string& line) { return overrideLabel(line) == label; });
    return lines;
}

std::vector<RunComparison> compareRuns(const fec::MappingTable& first,
                                       const fec::MappingTable& second) {
    std::vector<RunComparison> rows;
    const auto row = [&](const std::string& name) -> RunComparison& {
        for (RunComparison& existing : rows) {
            if (existing.region == name) {
                return existing;
            }
        }
        rows.push_back({name, std::nullopt, std::nullopt});
        return rows.back();
    };
    for (const fec::RegionMapping& region : first.regions) {
        row(region.region).first = region.parts;
    }
    for (const fec::RegionMapping& region : second.regions) {
        row(region.region).second = region.parts;
    }
    return rows;
}

std::filesystem::path comparisonTableFile(const std::filesystem::path& fileOrFolder) {
    namespace fs = std::filesystem;
    std::error_code error;
    if (!fs::is_directory(fileOrFolder, error)) {
        if (!fs::exists(fileOrFolder, error)) {
            throw Error::inFile(fileOrFolder.string(), "no such mapping table or run folder");
        }
        return fileOrFolder;
    }
    if (fs::exists(fileOrFolder / "mapping.json", error)) {
        return fileOrFolder / "mapping.json";
    }
    std::vector<fs::path> tables;
    for (const fs::directory_entry& entry : fs::directory_iterator(fileOrFolder, error)) {
        if (entry.path().extension() != ".json") {
            continue;
        }
        try {
            (void)fec::loadMappingTable(entry.path());
            tables.push_back(entry.path());
        } catch (const Error&) {
            // Another kind of document: not a candidate.
        }
    }
    if (tables.size() != 1) {
        throw Error::inFile(fileOrFolder.string(),
                            tables.empty() ? "the folder holds no mapping table"
                                           : "the folder holds " + std::to_string(tables.size()) +
                                                 " mapping tables: name one");
    }
    return tables.front();
}

bool sameExpression(const fec::ExpressionRef& a, const fec::ExpressionRef& b) {
    return a.label == b.label && a.values == b.values;
}

int RegionPairComparison::differing() const {
    return static_cast<int>(std::count_if(rows.begin(), rows.end(),
                                          [](const PairComparisonRow& r) { return r.differs; }));
}

std::vector<RegionPairComparison> comparePairs(const fec::MappingTable& first,
                                               const fec::MappingTable& second) {
    std::vector<RegionPairComparison> result;
    for (const RunComparison& numbers : compareRuns(first, second)) {
        RegionPairComparison region{numbers.region, numbers.first, numbers.second, {}};
        const auto rowOf = [&](const fec::ExpressionRef& source) -> PairComparisonRow& {
            for (PairComparisonRow& row : region.rows) {
                if (row.source.label == source.label) {
                    return row;
                }
            }
            region.rows.push_back({source, false, false, std::nullopt, std::nullopt, false});
            return region.rows.back();
        };
        // By position, not address: a run may be compared with itself.
        for (const bool isFirst : {true, false}) {
            const fec::MappingTable& table = isFirst ? first : second;
            const auto mapping = std::find_if(
                table.regions.begin(), table.regions.end(),
                [&](const fec::RegionMapping& m) { return m.region == numbers.region; });
            if (mapping == table.regions.end()) {
                continue;
            }
            for (const fec::MappingPair& pair : mapping->forward) {
                PairComparisonRow& row = rowOf(pair.source);
                (isFirst ? row.inFirst : row.inSecond) = true;
                (isFirst ? row.first : row.second) = pair.target;
            }
        }
        for (PairComparisonRow& row : region.rows) {
            row.differs = row.inFirst != row.inSecond ||
                          row.first.has_value() != row.second.has_value() ||
                          (row.first && !sameExpression(*row.first, *row.second));
        }
        result.push_back(std::move(region));
    }
    return result;
}

const pipeline::MappingResult& ReviewSources::mapping() const {
    if (!result) {
        throw Error::inFile("review", "the Review node has not run");
    }
    return result->as<pipeline::MappingResult>();
}
const pipeline::Analysis* ReviewSources::analysisValue() const {
    return analysis ? &analysis->as<pipeline::Analysis>() : nullptr;
}
const FaceModel* ReviewSources::sourceModel() const {
    return sourceFace ? &pipeline::faceModelOf(*sourceFace) : nullptr;
}
const FaceModel* ReviewSources::targetModel() const {
    return targetFace ? &pipeline::faceModelOf(*targetFace) : nullptr;
}
const RegionSet* ReviewSources::sourceRegions() const {
    return sourceLabels ? &sourceLabels->as<RegionSet>() : nullptr;
}
const RegionSet* ReviewSources::targetRegions() const {
    return targetLabels ? &targetLabels->as<RegionSet>() : nullptr;
}
const ExpressionSet* ReviewSources::sourceExpressions() const {
    return sourceSet ? &sourceSet->as<ExpressionSet>() : nullptr;
}
const ExpressionSet* ReviewSources::targetExpressions() const {
    return targetSet ? &targetSet->as<ExpressionSet>() : nullptr;
}

pipeline::NodeId findNodeOfKind(const pipeline::Graph& graph, const std::string& kind) {
    for (pipeline::NodeId id : graph.topologicalOrder()) {
        if (graph.node(id)->kind == kind) {
            return id;
        }
    }
    return 0;
}

namespace {

// The studio's and `facemap report`'s view: the graph as it is and the evaluator's cache.
class GraphView final : public pipeline::PipelineView {
  public:
    GraphView(const pipeline::Graph& graph, const pipeline::Evaluator& evaluator)
        : graph_(graph), evaluator_(evaluator) {}
    std::string kindOf(pipeline::NodeId node) const override {
        const pipeline::Node* found = graph_.node(node);
        return found ? found->kind : std::string();
    }
    std::optional<pipeline::Connection> inputConnection(pipeline::NodeId node,
                                                        int port) const override {
        return graph_.node(node) ? graph_.inputConnection(node, port) : std::nullopt;
    }
    std::optional<pipeline::PortValue> output(pipeline::NodeId node, int port) const override {
        return evaluator_.output(node, port);
    }

  private:
    const pipeline::Graph& graph_;
    const pipeline::Evaluator& evaluator_;
};

}  // namespace

ReviewSources collectReviewSources(const pipeline::Graph& graph,
                                   const pipeline::Evaluator& evaluator,
                                   pipeline::NodeId reviewNode) {
    return collectReviewSources(GraphView(graph, evaluator), reviewNode);
}

ReviewSources collectReviewSources(const pipeline::PipelineView& view,
                                   pipeline::NodeId reviewNode) {
    ReviewSources sources;
    sources.reviewNode = reviewNode;
    sources.result = view.output(reviewNode, 0);
    if (!sources.result || sources.result->type != pipeline::PortType::Review) {
        sources.result.reset();
        return sources;
    }
    const auto input = [&](pipeline::NodeId node, int port) -> std::optional<pipeline::PortValue> {
        const auto connection = view.inputConnection(node, port);
        if (!connection) {
            return std::nullopt;
        }
        return view.output(connection->fromNode, connection->fromPort);
    };
    const auto from = [&](pipeline::NodeId node, int port) -> pipeline::NodeId {
        const auto connection = view.inputConnection(node, port);
        return connection ? connection->fromNode : 0;
    };
    // Along the first inputs back to the static analysis (Review <- Dynamic <- Static); the
    // dynamic analysis' second input is the parameters (and their training history).
    pipeline::NodeId node = from(reviewNode, 0);
    while (node != 0 && view.kindOf(node) != "static-analysis") {
        if (view.kindOf(node) == "dynamic-analysis" && !sources.parameters) {
            sources.parameters = input(node, 1);
        }
        node = from(node, 0);
    }
    if (node == 0) {
        return sources;
    }
    sources.analysis = view.output(node, 0);
    sources.sourceSet = input(node, 0);
    sources.sourceLabels = input(node, 1);
    sources.targetSet = input(node, 2);
    sources.targetLabels = input(node, 3);
    const auto faceOf = [&](pipeline::NodeId expressions) -> std::optional<pipeline::PortValue> {
        // Extract <- Load face, or a Robot face's own face port; anything else in between is
        // followed by its first input.
        for (pipeline::NodeId upstream = expressions; upstream != 0; upstream = from(upstream, 0)) {
            auto value = view.output(upstream, 0);
            if (value && value->type == pipeline::PortType::Face) {
                return value;
            }
        }
        return std::nullopt;
    };
    sources.sourceFace = faceOf(from(node, 0));
    sources.targetFace = faceOf(from(node, 2));
    return sources;
}

}  // namespace fm::review

namespace fm::review {

void addTrainingEvent(TrainingCurves& curves, const nlohmann::json& event) {
    const char* const origin = "training event";
    for (const char* key : {"region", "iteration", "swarmBest", "median"}) {
        if (!event.contains(key)) {
            throw Error::atField(origin, key, "missing");
        }
    }
    const std::string region = event.at("region").get<std::string>();
    const auto found = std::find_if(curves.begin(), curves.end(),
                                    [&](const auto& entry) { return entry.first == region; });
    TrainingCurve& curve =
        found != curves.end() ? found->second : curves.emplace_back(region, TrainingCurve{}).second;
    const nlohmann::json& swarms = event.at("swarmBest");
    double best = std::numeric_limits<double>::infinity();
    if (swarms.is_array()) {
        for (const auto& value : swarms) {
            best = std::min(best, value.get<double>());
        }
    } else {
        best = swarms.get<double>();
    }
    curve.iterations.push_back(event.at("iteration").get<double>());
    curve.best.push_back(best);
    curve.median.push_back(event.at("median").get<double>());
}

}  // namespace fm::review

namespace fm::review {

TrainingCurves trainingCurvesOf(const ReviewSources& sources) {
    TrainingCurves curves;
    if (!sources.parameters || sources.parameters->type != pipeline::PortType::Parameters) {
        return curves;
    }
    const auto& trained = sources.parameters->as<pipeline::TrainedParameters>();
    // Table order, so the chart's panels follow the report's regions.
    std::vector<std::string> order;
    if (sources.ready()) {
        for (const fec::RegionMapping& region : sources.mapping().table.regions) {
            order.push_back(region.region);
        }
    }
    for (const auto& [region, history] : trained.history) {
        if (std::find(order.begin(), order.end(), region) == order.end()) {
            order.push_back(region);
        }
    }
    for (const std::string& region : order) {
        const auto found = trained.history.find(region);
        if (found != trained.history.end() && !found->second.iterations.empty()) {
            curves.emplace_back(region, TrainingCurve{found->second.iterations, found->second.best,
                                                      found->second.median});
        }
    }
    return curves;
}

}  // namespace fm::review
