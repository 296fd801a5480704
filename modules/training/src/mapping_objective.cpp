#include "facemap/training/mapping_objective.hpp"

#include <cmath>
#include <limits>

namespace fm::training {

namespace {
struct MappingWorkspace final : ObjectiveWorkspace {
    fec::Workspace scratch;
};
}  // namespace

std::vector<Interval> mappingBounds() {
    std::vector<Interval> bounds;
    for (int half = 0; half < 2; ++half) {
        for (int w = 0; w < fec::kWeightCount; ++w) {
            bounds.push_back({-1.0, 1.0});
        }
        bounds.push_back({0.0, std::sqrt(4.0 * 17.0)});
        bounds.push_back({0.0, std::sqrt(8.0 * 8.0 + 3.0 * 3.0)});
    }
    return bounds;
}

double RegionMappingObjective::evaluate(std::span<const double> position,
                                        ObjectiveWorkspace& workspace) const {
    for (double value : position) {
        if (!std::isfinite(value)) {
            return std::numeric_limits<double>::infinity();
        }
    }
    return problem_.fitness(position, static_cast<MappingWorkspace&>(workspace).scratch);
}

std::unique_ptr<ObjectiveWorkspace> RegionMappingObjective::makeWorkspace() const {
    return std::make_unique<MappingWorkspace>();
}

}  // namespace fm::training
