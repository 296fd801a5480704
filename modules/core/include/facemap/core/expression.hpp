#pragma once
// Expressions (ALGORITHM.md §1): a parameter vector and the vertex positions it gives.
// An expression set is data: extracted from a deformer, recorded from a robot, or loaded.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facemap/core/mesh.hpp"
#include "facemap/core/progress.hpp"

namespace fm {

class FaceModel;

struct Expression {
    Eigen::VectorXd parameters;  // one value per parameter of the face
    Positions positions;         // one row per vertex
    int parameter = -1;          // the single parameter it was made from, -1 if several
    double intensity = 0.0;      // the value of that parameter
};

struct ExpressionSet {
    std::string faceName;
    std::vector<std::string> parameterNames;
    Positions neutral;
    std::vector<Expression> expressions;
    // For a measured set (a robot's): the displacement its measurement noise can fake; the
    // mapping engine's noise threshold never goes below it (ALGORITHM.md §1). 0 if computed.
    double measurementNoise = 0.0;

    [[nodiscard]] int vertexCount() const { return static_cast<int>(neutral.rows()); }
    [[nodiscard]] int size() const { return static_cast<int>(expressions.size()); }
    // "jaw_drop@0.5" for single-parameter expressions, "expression 7" otherwise.
    [[nodiscard]] std::string label(int expression) const;
    // Throws fm::Error if sizes disagree or a value is not finite.
    void validate(const std::string& origin) const;
};

struct ExtractionOptions {
    // Parameter selectors: exact names or globs ("AUV*", "*brow*"); empty = every
    // expressive parameter.
    std::vector<std::string> parameters;
    // Fractions of the positive range (negative values: of the negative range).
    std::vector<double> intensities{0.25, 0.5, 0.75, 1.0};
};

// Names of the face's parameters matched by the selectors, in the face's order.
// Throws fm::Error naming a selector that matches nothing.
[[nodiscard]] std::vector<int> selectParameters(const FaceModel& face,
                                                const std::vector<std::string>& selectors);
[[nodiscard]] bool globMatch(const std::string& pattern, const std::string& text);

// Thesis 3.4: one expression per chosen parameter and non-neutral intensity.
[[nodiscard]] ExpressionSet extractExpressions(const FaceModel& face,
                                               const ExtractionOptions& options,
                                               const ProgressCallback& progress = {});

}  // namespace fm
