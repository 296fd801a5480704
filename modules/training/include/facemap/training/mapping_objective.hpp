#pragma once
// The PSO objective of one region of one pair of faces: the reflexive-mapping fitness of
// ALGORITHM.md §6 over the 32-dimensional position of §7, with the constrained PSO's bounds.

#include <vector>

#include "facemap/fec/region_problem.hpp"
#include "facemap/training/objective.hpp"

namespace fm::training {

// Weights in [-1, 1]; r_s in [0, sqrt(4 * 17)], the diameter of the weighted descriptor
// space; r_d in [0, sqrt(8^2 + 3^2)], the diameter of the per-cluster error-point space.
[[nodiscard]] std::vector<Interval> mappingBounds();

class RegionMappingObjective final : public Objective {
  public:
    // `problem` must outlive the objective.
    explicit RegionMappingObjective(const fec::RegionProblem& problem) : problem_(problem) {}

    [[nodiscard]] int dimensions() const override { return fec::kPositionDimensions; }
    [[nodiscard]] std::vector<Interval> bounds() const override { return mappingBounds(); }
    // +infinity for a position with a non-finite value (an original-PSO particle that has
    // diverged); negative radii are evaluated as 0 by the mapping itself.
    [[nodiscard]] double evaluate(std::span<const double> position,
                                  ObjectiveWorkspace& workspace) const override;
    [[nodiscard]] std::unique_ptr<ObjectiveWorkspace> makeWorkspace() const override;

    [[nodiscard]] const fec::RegionProblem& problem() const { return problem_; }

  private:
    const fec::RegionProblem& problem_;
};

}  // namespace fm::training
