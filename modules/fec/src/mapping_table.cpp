#include "facemap/fec/mapping_table.hpp"

#include <algorithm>
#include <map>

namespace fm::fec {
namespace {

ExpressionRef reference(const FaceRegionSummary& face, const std::vector<std::string>& names,
                        const Eigen::VectorXd& values, int listEntry) {
    ExpressionRef ref;
    ref.expression = face.expressions[static_cast<std::size_t>(listEntry)];
    ref.label = face.expressionLabels[static_cast<std::size_t>(listEntry)];
    for (Eigen::Index k = 0; k < values.size(); ++k) {
        if (values[k] != 0.0) {
            ref.values.emplace_back(names[static_cast<std::size_t>(k)], values[k]);
        }
    }
    if (ref.values.size() == 1) {
        ref.parameter = ref.values.front().first;
        ref.intensity = ref.values.front().second;
    }
    return ref;
}

}  // namespace

RegionMapping describeRegion(const RegionProblem& problem, const MappingParameters& parameters,
                             const RegionEvaluation& evaluation) {
    RegionMapping mapping;
    mapping.region = problem.regionName();
    mapping.criterion = problem.criterion();
    mapping.parameters = parameters;
    mapping.parts = evaluation.parts;
    mapping.sourceActiveVertices = static_cast<int>(problem.source().activeVertices.size());
    mapping.targetActiveVertices = static_cast<int>(problem.target().activeVertices.size());
    auto sourceRef = [&](int entry) {
        return reference(problem.source(), problem.sourceParameterNames(),
                         problem.sourceParameters(entry), entry);
    };
    auto targetRef = [&](int entry) {
        return reference(problem.target(), problem.targetParameterNames(),
                         problem.targetParameters(entry), entry);
    };
    for (std::size_t j = 0; j < evaluation.forward.target.size(); ++j) {
        MappingPair pair{sourceRef(static_cast<int>(j)), std::nullopt};
        if (evaluation.forward.target[j] >= 0) {
            pair.target = targetRef(evaluation.forward.target[j]);
        }
        mapping.forward.push_back(std::move(pair));
    }
    for (std::size_t j = 0; j < evaluation.backward.target.size(); ++j) {
        MappingPair pair{targetRef(static_cast<int>(j)), std::nullopt};
        if (evaluation.backward.target[j] >= 0) {
            pair.target = sourceRef(evaluation.backward.target[j]);
        }
        mapping.backward.push_back(std::move(pair));
    }
    return mapping;
}

std::vector<CombinedMapping> combineRegions(const std::vector<RegionMapping>& regions,
                                            const std::vector<std::string>& targetParameters) {
    struct Accumulator {
        ExpressionRef source;
        std::map<std::string, std::pair<double, int>> sums;  // parameter -> (sum, count)
        std::vector<std::string> regions;
    };
    std::map<int, Accumulator> bySource;  // ordered by source expression index
    for (const RegionMapping& region : regions) {
        for (const MappingPair& pair : region.forward) {
            Accumulator& acc = bySource[pair.source.expression];
            acc.source = pair.source;
            if (!pair.target) {
                continue;
            }
            acc.regions.push_back(region.region);
            for (const auto& [name, value] : pair.target->values) {
                if (value != 0.0) {
                    auto& [sum, count] = acc.sums[name];
                    sum += value;
                    ++count;
                }
            }
        }
    }
    std::vector<CombinedMapping> combined;
    for (auto& [index, acc] : bySource) {
        CombinedMapping row;
        row.source = acc.source;
        row.regions = acc.regions;
        for (const std::string& name : targetParameters) {
            const auto found = acc.sums.find(name);
            if (found != acc.sums.end()) {
                row.target.emplace_back(name, found->second.first / found->second.second);
            }
        }
        // Names the target list does not know (a hand-edited table) still appear, sorted.
        for (const auto& [name, sumCount] : acc.sums) {
            if (std::find(targetParameters.begin(), targetParameters.end(), name) ==
                targetParameters.end()) {
                row.target.emplace_back(name, sumCount.first / sumCount.second);
            }
        }
        combined.push_back(std::move(row));
    }
    return combined;
}

}  // namespace fm::fec
