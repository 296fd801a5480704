#pragma once
// What RegionProblem precomputes (private to the library).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facemap/fec/region_problem.hpp"

namespace fm::fec::detail {

// One face's side of a region.
struct FaceData {
    FaceRegionSummary summary;
    int vertexCount = 0;              // S: active vertices
    int expressionCount = 0;          // E: the region's expression list
    std::vector<double> descriptors;  // S x 17 row-major: the s_i of §3 step 1
    std::vector<double> movement;     // E x S x 11: memberships of every listed expression
    // The same, sparse per expression (vertex-major, then column): the non-zero entries of
    // expression e are [nonZeroStart[e], nonZeroStart[e + 1]).
    std::vector<int> nonZeroStart;
    std::vector<int> nonZeroVertex;
    std::vector<int> nonZeroColumn;
    std::vector<double> nonZeroValue;
    std::vector<Eigen::VectorXd> parameters;  // per list entry
    std::vector<std::string> parameterNames;
};

struct ProblemData {
    std::string region;
    RejectionCriterion criterion = RejectionCriterion::Angle;
    MappingOptions options;
    FaceData source;
    FaceData target;
    // fit_map (§6) of the source: for list entries j (original) and k (reconstruction),
    // sum over active vertices of |x_i(k) - x_i(j)| / max_j d_ij in 3D, row-major E x E;
    // and the same against the neutral face.
    std::vector<double> reconstructionError;
    std::vector<double> neutralError;
    std::vector<double> sourceDisplacement;     // E x S x 3, for per-vertex errors
    std::vector<double> sourceMaxDisplacement;  // S
};

}  // namespace fm::fec::detail
