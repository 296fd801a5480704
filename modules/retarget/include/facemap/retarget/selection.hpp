#pragma once
// Selection variants for retargeting, run on top of one region's mapping (fec's RegionProblem
// with explain = true: static weights W, error points and rejection per candidate):
//
//  - switch penalty (temporal quality): ALGORITHM.md §4 step 7 with a cost `switchPenalty`
//    (in error-point units, like A/C) added to a candidate whose target parameter differs
//    from the one chosen for the next lower intensity of the same source parameter (same side
//    of neutral; intensities are visited from neutral outwards). Clusters are scored by
//    their best passing member's (A + penalty, M), members by (M + penalty, A, row). With
//    penalty 0 this is exactly the spec's selection (tested).
//  - blended mapping (the thesis's first item of future work): a source expression maps to a
//    non-negative combination sum_k alpha_k eb_k of the target expressions that pass its
//    rejection test, alpha from non-negative least squares in the fuzzy space:
//    min |sum_k alpha_k WDYNb_k - WDYNa_ea| (all C x 11 entries) over alpha >= 0. The mapped
//    target parameter vector is sum_k alpha_k p(eb_k); components below `blendFloor` x the
//    largest are dropped, at most `maxComponents` kept (the largest), the rest re-solved.
//    (Memberships are not linear in the parameters, so this is a model of "how much of each
//    target movement the source has", not an exact inverse.)
//
// The reflexive fitness is recomputed for the result (§6, fit_map_failed = neutral): the
// backward mapping g stays one-to-one; a blended forward mapping reconstructs
// X0 + sum_k alpha_k (X(g(eb_k)) - X0) (exact for a linear source face such as CANDIDE-3),
// counts as restored when its dominant component (largest alpha) maps back to ea, and M2
// counts distinct dominant components. So fit_restored and fit_lost still reward restored and
// unique mappings. With neither option the result equals fec's evaluation (tested).

#include <span>
#include <vector>

#include "facemap/core/expression.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/fec/region_problem.hpp"

namespace fm::retarget {

struct SelectionOptions {
    double switchPenalty = 0.0;
    bool blended = false;
    int maxComponents = 3;
    double blendFloor = 0.05;
};

struct BlendComponent {
    int targetEntry = -1;  // target list entry
    double weight = 0.0;
};

struct RegionSelection {
    fec::RegionMapping mapping;  // pairs with the (possibly blended) targets, recomputed parts
    // Per source list entry: the components (one with weight 1 for a one-to-one mapping;
    // empty when failed).
    std::vector<std::vector<BlendComponent>> forward;
    // Table switches of the forward mapping: neighbouring intensities of one source
    // parameter whose (dominant) target parameters differ.
    int switches = 0;
};

// `source`/`target`: the expression sets the problem was built from.
[[nodiscard]] RegionSelection selectRegion(const fec::RegionProblem& problem,
                                           const ExpressionSet& source, const ExpressionSet& target,
                                           std::span<const double> position,
                                           const SelectionOptions& options);

// The fitness of selectRegion, for a PSO.
[[nodiscard]] double selectionFitness(const fec::RegionProblem& problem,
                                      const ExpressionSet& source, const ExpressionSet& target,
                                      std::span<const double> position,
                                      const SelectionOptions& options);

}  // namespace fm::retarget
