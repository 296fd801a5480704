#pragma once
// Options of one mapping (ALGORITHM.md §1-§6; each with the spec's default) and the 16 + 16
// parameters the PSO controls (§7, thesis Table 4).

#include <array>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "facemap/fec/membership.hpp"
#include "facemap/fec/subclust.hpp"

namespace fm::fec {

enum class RejectionCriterion {
    Angle,    // a candidate fails if the movement it adds exceeds theta_A of the larger mass
    Neutral,  // a candidate fails unless it is better than not moving the target at all
};
enum class DistanceNormalisation {
    Vertex,  // n = |d| / the largest displacement of that vertex (default)
    Region,  // n = |d| / the largest displacement of any active vertex of the region
};
enum class FailedMappingCost {
    Neutral,  // a failed mapping reconstructs the neutral face: it costs its full movement
    Skip,     // the thesis's literal reading: failed mappings are left out of fit_map
};

// A_added of the angle criterion (§4 step 4). The spec writes `max(0, -ERR)` with
// ERR = WDYNb - WDYNa, but calls those entries "movement the target adds" and the angle rule
// "movement the source does not have"; the default follows the words, the option the formula.
enum class AddedMovement {
    TargetAdds,      // sum of max(0, WDYNb - WDYNa): movement the target has and the source not
    LiteralFormula,  // sum of max(0, WDYNa - WDYNb): the formula as printed
};

[[nodiscard]] std::string_view toString(RejectionCriterion criterion);
[[nodiscard]] std::string_view toString(DistanceNormalisation normalisation);
[[nodiscard]] std::string_view toString(FailedMappingCost cost);
[[nodiscard]] std::string_view toString(AddedMovement added);
// Throw fm::Error naming `field` for an unknown name.
[[nodiscard]] RejectionCriterion rejectionCriterionFromString(std::string_view text,
                                                              const std::string& field);
[[nodiscard]] DistanceNormalisation distanceNormalisationFromString(std::string_view text,
                                                                    const std::string& field);
[[nodiscard]] FailedMappingCost failedMappingCostFromString(std::string_view text,
                                                            const std::string& field);
[[nodiscard]] AddedMovement addedMovementFromString(std::string_view text,
                                                    const std::string& field);

// tau = max(relative * the largest 2D displacement of any labelled vertex of the region in
// any expression of the face, floor); floor = absoluteFloor when > 0 (a measured face sets its
// measurement noise), else floorRelativeToDiagonal * the neutral bounding-box diagonal.
struct NoiseOptions {
    double relative = 1e-3;
    double floorRelativeToDiagonal = 1e-9;
    double absoluteFloor = 0.0;
};

struct MappingOptions {
    NoiseOptions sourceNoise;
    NoiseOptions targetNoise;
    DistanceNormalisation distanceNormalisation = DistanceNormalisation::Vertex;
    // Rejection per region name; regions not listed use `otherRegionsCriterion` (the thesis
    // used `neutral` for the mouth and `angle` for jaw and eyebrows).
    std::map<std::string, RejectionCriterion> regionCriteria{
        {"mouth", RejectionCriterion::Neutral}};
    RejectionCriterion otherRegionsCriterion = RejectionCriterion::Angle;
    double angleThreshold = 0.5;  // theta_A of the angle criterion
    AddedMovement addedMovement = AddedMovement::TargetAdds;
    FailedMappingCost fitMapFailed = FailedMappingCost::Neutral;
    MembershipOptions memberships;
    ClusterShape clustering;  // both stages (static vertices, dynamic error points)

    [[nodiscard]] RejectionCriterion criterionFor(const std::string& region) const;
    void validate() const;  // throws fm::Error naming the bad option
};

// Layout of one half of a position (§7): 0-5 static position weights, 6-9 up/down/left/right
// weights, 10 the weight shared by the four diagonals, 11-13 distance weights, 14 r_s, 15 r_d.
inline constexpr int kWeightCount = 14;
inline constexpr int kDirectionDimensions = 16;
inline constexpr int kPositionDimensions = 2 * kDirectionDimensions;  // forward, backward
inline constexpr int kStaticRadiusIndex = 14;
inline constexpr int kDynamicRadiusIndex = 15;
inline constexpr std::array<std::string_view, kDirectionDimensions> kDimensionNames{
    "w_left",     "w_centre",  "w_right",     "w_bottom",     "w_middle",   "w_top",
    "w_up",       "w_down",    "w_move_left", "w_move_right", "w_diagonal", "w_subtle",
    "w_moderate", "w_extreme", "r_static",    "r_dynamic"};

// Parameters of one direction of the mapping.
struct DirectionParameters {
    std::array<double, kWeightCount> weights{};
    double staticRadius = 0.0;   // r_s; a negative value is evaluated as 0
    double dynamicRadius = 0.0;  // r_d; a negative value is evaluated as 0

    // The 17 per-function weights w of §3 step 2 (the diagonal weight used four times).
    [[nodiscard]] std::array<double, kMembershipFunctions> expandedWeights() const;
};

struct MappingParameters {
    DirectionParameters forward;   // source -> target
    DirectionParameters backward;  // target -> source

    [[nodiscard]] std::array<double, kPositionDimensions> position() const;
    // Throws fm::Error unless `position` has 32 finite values.
    [[nodiscard]] static MappingParameters fromPosition(std::span<const double> position);

    // The documented "manual" parameter set (see mapping_options.cpp for the reasoning):
    // every weight 1, r_s = 2, r_d = 0.5 in both directions.
    [[nodiscard]] static MappingParameters manualDefaults();
};

}  // namespace fm::fec
