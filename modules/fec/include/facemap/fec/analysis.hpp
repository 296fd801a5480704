#pragma once
// Single stages of the mapping (ALGORITHM.md §3-§4), the very code RegionProblem runs,
// exposed for tests and for tools that want to look at one stage.

#include "facemap/fec/subclust.hpp"

namespace fm::fec {

struct StaticWeights {
    RowMatrix source;  // W_a, Sa x C
    RowMatrix target;  // W_b, Sb x C
};

// §3 steps 4-5: l_ij = (1 - (d_ij - min_j) / (max_j - min_j))^4 with min_j and max_j over the
// rows of both faces (l = 1 when max_j == min_j), then each column normalised within each
// face; a column that sums to 0 becomes uniform 1/S. All three matrices have the same number
// of columns (the descriptor length); `centres` has at least one row.
[[nodiscard]] StaticWeights staticWeights(const RowMatrix& weightedSource,
                                          const RowMatrix& weightedTarget,
                                          const RowMatrix& centres);

}  // namespace fm::fec
