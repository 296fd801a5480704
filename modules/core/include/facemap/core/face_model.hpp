#pragma once
// A parameterised face: neutral mesh, named parameters with ranges, deformers.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "facemap/core/deformer.hpp"
#include "facemap/core/mesh.hpp"

namespace fm {

enum class FaceKind { Shape, Muscle, Robot };
[[nodiscard]] std::string toString(FaceKind kind);

struct Parameter {
    std::string name;
    double minimum = 0.0;
    double maximum = 1.0;
    double neutral = 0.0;
    std::string group;        // "action unit", "shape unit", "muscle", "jaw", "morph target", ...
    std::string description;  // free text shown in tools
    // Taken by default expression extraction. Shape units (face proportions) are not
    // expressions: a face keeps them as parameters for the studio, but extraction skips
    // them unless they are asked for by name.
    bool expressive = true;
};

class FaceModel {
public:
    std::string name;        // short id, e.g. "candide3"
    std::string title;       // human-readable
    FaceKind kind = FaceKind::Shape;
    std::string sourcePath;  // the file or folder it was read from
    Mesh neutral;
    std::vector<Parameter> parameters;
    std::vector<std::unique_ptr<Deformer>> deformers;
    std::map<std::string, std::string> metadata;  // provenance, units, notes

    [[nodiscard]] int parameterCount() const { return static_cast<int>(parameters.size()); }
    [[nodiscard]] int vertexCount() const { return neutral.vertexCount(); }
    // -1 when there is no parameter of that name.
    [[nodiscard]] int parameterIndex(const std::string& parameterName) const;
    // All parameters at their neutral values.
    [[nodiscard]] Eigen::VectorXd neutralValues() const;
    // Vertex positions for the parameter vector (size parameterCount()).
    [[nodiscard]] Positions deform(const Eigen::VectorXd& values) const;
    // Throws fm::Error naming `origin` if the model is inconsistent (ranges, indices).
    void validate() const;
};

}  // namespace fm
