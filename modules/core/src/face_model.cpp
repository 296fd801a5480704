#include "facemap/core/face_model.hpp"

#include <cmath>

#include "facemap/core/error.hpp"

namespace fm {

std::string toString(FaceKind kind) {
    switch (kind) {
        case FaceKind::Shape:
            return "shape";
        case FaceKind::Muscle:
            return "muscle";
        case FaceKind::Robot:
            return "robot";
    }
    return "unknown";
}

int FaceModel::parameterIndex(const std::string& parameterName) const {
    for (int i = 0; i < parameterCount(); ++i) {
        if (parameters[static_cast<std::size_t>(i)].name == parameterName) {
            return i;
        }
    }
    return -1;
}

Eigen::VectorXd FaceModel::neutralValues() const {
    Eigen::VectorXd values(parameterCount());
    for (int i = 0; i < parameterCount(); ++i) {
        values[i] = parameters[static_cast<std::size_t>(i)].neutral;
    }
    return values;
}

Positions FaceModel::deform(const Eigen::VectorXd& values) const {
    if (values.size() != parameterCount()) {
        throw Error("face '" + name + "' has " + std::to_string(parameterCount()) +
                    " parameters, got a vector of " + std::to_string(values.size()));
    }
    Positions displacement = Positions::Zero(neutral.vertices.rows(), 3);
    for (const auto& deformer : deformers) {
        deformer->accumulate(neutral.vertices, values, displacement);
    }
    return neutral.vertices + displacement;
}

void FaceModel::validate() const {
    neutral.validate(sourcePath);
    for (const Parameter& parameter : parameters) {
        if (!std::isfinite(parameter.minimum) || !std::isfinite(parameter.maximum) ||
            parameter.minimum > parameter.maximum || parameter.neutral < parameter.minimum ||
            parameter.neutral > parameter.maximum) {
            throw Error::atField(sourcePath, "parameter " + parameter.name,
                                 "range [" + std::to_string(parameter.minimum) + ", " +
                                     std::to_string(parameter.maximum) +
                                     "] is empty or does not hold the neutral value");
        }
    }
    for (const auto& deformer : deformers) {
        for (int index : deformer->parameters()) {
            if (index < 0 || index >= parameterCount()) {
                throw Error::atField(sourcePath, deformer->kind(),
                                     "deformer reads parameter " + std::to_string(index) +
                                         " of " + std::to_string(parameterCount()));
            }
        }
    }
}

}  // namespace fm
