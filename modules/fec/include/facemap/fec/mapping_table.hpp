#pragma once
// The result of mapping one pair of faces (thesis 3.8.1): per region the source -> target
// pairs (or failed), the parameters and options it was made with and every fitness part; and
// the whole-face lookup table that combines the regions. Serialised by FaceMap::fec_io.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "facemap/fec/mapping_options.hpp"
#include "facemap/fec/region_problem.hpp"

namespace fm::fec {

struct ExpressionRef {
    int expression = -1;    // index in its face's expression set
    std::string label;      // "AUV10@0.5"
    std::string parameter;  // for a single-parameter expression; empty otherwise
    double intensity = 0.0;
    std::vector<std::pair<std::string, double>> values;  // the non-zero parameter values
};

struct MappingPair {
    ExpressionRef source;
    std::optional<ExpressionRef> target;  // empty: the mapping failed
};

struct RegionMapping {
    std::string region;
    RejectionCriterion criterion = RejectionCriterion::Angle;
    MappingParameters parameters;
    FitnessParts parts;
    int sourceActiveVertices = 0;
    int targetActiveVertices = 0;
    std::vector<MappingPair> forward;   // every source expression of the region, list order
    std::vector<MappingPair> backward;  // every target expression of the region
};

// One row of the whole-face table: a source expression and the target parameter values.
struct CombinedMapping {
    ExpressionRef source;
    std::vector<std::pair<std::string, double>> target;  // non-zero values, target order
    std::vector<std::string> regions;                    // the regions that mapped it
};

struct MappingTable {
    std::string sourceFace;
    std::string targetFace;
    std::vector<std::string> sourceParameters;
    std::vector<std::string> targetParameters;
    MappingOptions options;
    std::vector<RegionMapping> regions;
    std::vector<CombinedMapping> combined;  // see combineRegions
};

// The pairs of one evaluated region.
[[nodiscard]] RegionMapping describeRegion(const RegionProblem& problem,
                                           const MappingParameters& parameters,
                                           const RegionEvaluation& evaluation);

// End of §4: for each source expression mapped by at least one region, each target parameter
// is the mean of its non-zero values over the regions' mappings of it (0, i.e. left out, if
// none). Source expressions every region failed are listed with an empty target. Rows follow
// the source expression order; values follow `targetParameters`.
[[nodiscard]] std::vector<CombinedMapping> combineRegions(
    const std::vector<RegionMapping>& regions, const std::vector<std::string>& targetParameters);

}  // namespace fm::fec
