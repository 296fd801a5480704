#pragma once
// Small expression sets built directly (no deformer), for tests of the mapping engine.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facemap/core/expression.hpp"
#include "facemap/core/region.hpp"

namespace fm::test {

struct Move {
    int vertex = 0;
    Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // at intensity 1
};

struct ParameterMoves {
    std::string name;
    std::vector<Move> moves;
};

// One expression per parameter and intensity: neutral + intensity * displacement.
inline ExpressionSet makeExpressionSet(const std::string& face, const Positions& neutral,
                                       const std::vector<ParameterMoves>& parameters,
                                       const std::vector<double>& intensities = {0.25, 0.5, 0.75,
                                                                                 1.0}) {
    ExpressionSet set;
    set.faceName = face;
    set.neutral = neutral;
    for (const ParameterMoves& p : parameters) {
        set.parameterNames.push_back(p.name);
    }
    for (std::size_t k = 0; k < parameters.size(); ++k) {
        for (double t : intensities) {
            Expression e;
            e.parameters = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameters.size()));
            e.parameters[static_cast<Eigen::Index>(k)] = t;
            e.parameter = static_cast<int>(k);
            e.intensity = t;
            e.positions = neutral;
            for (const Move& m : parameters[k].moves) {
                e.positions.row(m.vertex) += t * m.displacement.transpose();
            }
            set.expressions.push_back(std::move(e));
        }
    }
    return set;
}

inline Region makeRegion(const std::string& name, std::vector<int> vertices) {
    Region r;
    r.name = name;
    r.vertices = std::move(vertices);
    return r;
}

// A 3 x 3 grid whose expressions all have distinct fuzzy descriptions; the centre vertex
// (4) never moves. Slight jitter keeps it free of exact symmetries.
inline ExpressionSet gridFace(const std::string& name = "grid") {
    Positions neutral(9, 3);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            neutral.row(3 * r + c) << c + 0.01 * r * c, r + 0.02 * c, 0.1 * ((r + c) % 2);
        }
    }
    using V = Eigen::Vector3d;
    return makeExpressionSet(
        name, neutral,
        {{"raise_bottom", {{0, V(0, 1.0, 0)}, {1, V(0, 0.8, 0.1)}, {2, V(0.1, 0.6, 0)}}},
         {"spread", {{3, V(-1.0, 0.1, 0)}, {5, V(1.0, 0.0, 0)}}},
         {"twist", {{6, V(0.7, 0.7, 0)}, {8, V(-0.7, -0.6, 0.2)}}},
         {"drop_top", {{6, V(0, -0.9, 0)}, {7, V(0.05, -1.0, 0)}, {8, V(0, -0.95, 0)}}},
         {"pucker", {{1, V(0, -0.4, 0.3)}, {7, V(0, 0.3, 0.3)}, {4, V(0, 0, 0.5)}}}});
}

}  // namespace fm::test
