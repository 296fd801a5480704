#include "facemap/fec/mapping_options.hpp"

#include <cmath>

#include "facemap/core/error.hpp"

namespace fm::fec {

std::string_view toString(RejectionCriterion criterion) {
    return criterion == RejectionCriterion::Angle ? "angle" : "neutral";
}

std::string_view toString(DistanceNormalisation normalisation) {
    return normalisation == DistanceNormalisation::Vertex ? "vertex" : "region";
}

std::string_view toString(FailedMappingCost cost) {
    return cost == FailedMappingCost::Neutral ? "neutral" : "skip";
}

std::string_view toString(AddedMovement added) {
    return added == AddedMovement::TargetAdds ? "target-adds" : "literal";
}

AddedMovement addedMovementFromString(std::string_view text, const std::string& field) {
    if (text == "target-adds") {
        return AddedMovement::TargetAdds;
    }
    if (text == "literal") {
        return AddedMovement::LiteralFormula;
    }
    throw Error::atField(
        "mapping options", field,
        "unknown added movement '" + std::string(text) + "' (target-adds or literal)");
}

RejectionCriterion rejectionCriterionFromString(std::string_view text, const std::string& field) {
    if (text == "angle") {
        return RejectionCriterion::Angle;
    }
    if (text == "neutral") {
        return RejectionCriterion::Neutral;
    }
    throw Error::atField(
        "mapping options", field,
        "unknown rejection criterion '" + std::string(text) + "' (angle or neutral)");
}

DistanceNormalisation distanceNormalisationFromString(std::string_view text,
                                                      const std::string& field) {
    if (text == "vertex") {
        return DistanceNormalisation::Vertex;
    }
    if (text == "region") {
        return DistanceNormalisation::Region;
    }
    throw Error::atField(
        "mapping options", field,
        "unknown distance normalisation '" + std::string(text) + "' (vertex or region)");
}

FailedMappingCost failedMappingCostFromString(std::string_view text, const std::string& field) {
    if (text == "neutral") {
        return FailedMappingCost::Neutral;
    }
    if (text == "skip") {
        return FailedMappingCost::Skip;
    }
    throw Error::atField("mapping options", field,
                         "unknown fit_map_failed '" + std::string(text) + "' (neutral or skip)");
}

RejectionCriterion MappingOptions::criterionFor(const std::string& region) const {
    const auto found = regionCriteria.find(region);
    return found == regionCriteria.end() ? otherRegionsCriterion : found->second;
}

namespace {

void checkNoise(const NoiseOptions& noise, const std::string& field) {
    if (!(std::isfinite(noise.relative) && noise.relative >= 0.0)) {
        throw Error::atField("mapping options", field + ".relative",
                             "must be a finite number >= 0");
    }
    if (!(std::isfinite(noise.floorRelativeToDiagonal) && noise.floorRelativeToDiagonal >= 0.0)) {
        throw Error::atField("mapping options", field + ".floor_relative_to_diagonal",
                             "must be a finite number >= 0");
    }
    if (!(std::isfinite(noise.absoluteFloor) && noise.absoluteFloor >= 0.0)) {
        throw Error::atField("mapping options", field + ".absolute_floor",
                             "must be a finite number >= 0");
    }
}

}  // namespace

void MappingOptions::validate() const {
    checkNoise(sourceNoise, "source_noise");
    checkNoise(targetNoise, "target_noise");
    if (!(std::isfinite(angleThreshold) && angleThreshold >= 0.0)) {
        throw Error::atField("mapping options", "angle_threshold", "must be a finite number >= 0");
    }
    memberships.validate();
    if (!(std::isfinite(clustering.squash) && clustering.squash > 0.0)) {
        throw Error::atField("mapping options", "clustering.squash", "must be finite and > 0");
    }
    if (!std::isfinite(clustering.accept) || !std::isfinite(clustering.reject)) {
        throw Error::atField("mapping options", "clustering", "accept and reject must be finite");
    }
}

std::array<double, kMembershipFunctions> DirectionParameters::expandedWeights() const {
    std::array<double, kMembershipFunctions> w{};
    for (int k = 0; k < 10; ++k) {  // 6 static + up, down, left, right
        w[static_cast<std::size_t>(k)] = weights[static_cast<std::size_t>(k)];
    }
    for (int k = 10; k < 14; ++k) {  // the four diagonals share one weight
        w[static_cast<std::size_t>(k)] = weights[10];
    }
    for (int k = 0; k < 3; ++k) {  // subtle, moderate, extreme
        w[static_cast<std::size_t>(14 + k)] = weights[static_cast<std::size_t>(11 + k)];
    }
    return w;
}

std::array<double, kPositionDimensions> MappingParameters::position() const {
    std::array<double, kPositionDimensions> p{};
    const DirectionParameters* halves[2] = {&forward, &backward};
    for (int h = 0; h < 2; ++h) {
        const DirectionParameters& half = *halves[h];
        double* out = p.data() + h * kDirectionDimensions;
        for (int k = 0; k < kWeightCount; ++k) {
            out[k] = half.weights[static_cast<std::size_t>(k)];
        }
        out[kStaticRadiusIndex] = half.staticRadius;
        out[kDynamicRadiusIndex] = half.dynamicRadius;
    }
    return p;
}

MappingParameters MappingParameters::fromPosition(std::span<const double> position) {
    if (position.size() != static_cast<std::size_t>(kPositionDimensions)) {
        throw Error::atField("mapping parameters", "position",
                             "has " + std::to_string(position.size()) + " values, needs " +
                                 std::to_string(kPositionDimensions));
    }
    MappingParameters parameters;
    DirectionParameters* halves[2] = {&parameters.forward, &parameters.backward};
    for (int h = 0; h < 2; ++h) {
        const double* in = position.data() + h * kDirectionDimensions;
        for (int k = 0; k < kDirectionDimensions; ++k) {
            if (!std::isfinite(in[k])) {
                throw Error::atField(
                    "mapping parameters",
                    "position[" + std::to_string(h * kDirectionDimensions + k) + "]",
                    "is not a finite number");
            }
        }
        DirectionParameters& half = *halves[h];
        for (int k = 0; k < kWeightCount; ++k) {
            half.weights[static_cast<std::size_t>(k)] = in[k];
        }
        half.staticRadius = in[kStaticRadiusIndex];
        half.dynamicRadius = in[kDynamicRadiusIndex];
    }
    return parameters;
}

// The manual parameter set (thesis 4.1 compares the PSO against "default manual parameters").
// Every weight 1: no membership function is favoured. r_s = 2, about a quarter of the diameter
// of the weighted descriptor space (sqrt(4 * 17) = 8.2): 4-6 static clusters on the shipped
// faces' regions instead of one per vertex. r_d = 0.5, about a seventeenth of the diameter of
// the per-cluster error space (sqrt(8^2 + 3^2) = 8.5): fine enough that a target movement in
// the right direction forms a cluster of its own (with r_d = 1 one cluster swallows the
// candidates and the smallest distance error alone decides: CANDIDE's brow lowerer then maps
// to a frontalis instead of the corrugator). Chosen among round values on candide3 -> waters;
// README "Mapping" lists the parts it gives there.
MappingParameters MappingParameters::manualDefaults() {
    DirectionParameters half;
    half.weights.fill(1.0);
    half.staticRadius = 2.0;
    half.dynamicRadius = 0.5;
    return {half, half};
}

}  // namespace fm::fec
