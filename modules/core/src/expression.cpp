#include "facemap/core/expression.hpp"

#include <cmath>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/core/face_model.hpp"

namespace fm {

std::string ExpressionSet::label(int expression) const {
    const Expression& e = expressions.at(static_cast<std::size_t>(expression));
    if (e.parameter >= 0 && e.parameter < std::ssize(parameterNames)) {
        std::ostringstream text;
        text << parameterNames[static_cast<std::size_t>(e.parameter)] << '@' << e.intensity;
        return text.str();
    }
    return "expression " + std::to_string(expression);
}

void ExpressionSet::validate(const std::string& origin) const {
    if (!neutral.allFinite()) {
        throw Error::atField(origin, "neutral", "a neutral position is not a finite number");
    }
    for (int e = 0; e < size(); ++e) {
        const Expression& expression = expressions[static_cast<std::size_t>(e)];
        const std::string field = "expressions[" + std::to_string(e) + "]";
        if (expression.parameters.size() != std::ssize(parameterNames)) {
            throw Error::atField(origin, field + ".parameters",
                                 "has " + std::to_string(expression.parameters.size()) +
                                     " values for " + std::to_string(parameterNames.size()) +
                                     " parameters");
        }
        if (expression.positions.rows() != neutral.rows()) {
            throw Error::atField(origin, field + ".positions",
                                 "has " + std::to_string(expression.positions.rows()) +
                                     " vertices, the neutral face has " +
                                     std::to_string(neutral.rows()));
        }
        if (!expression.parameters.allFinite() || !expression.positions.allFinite()) {
            throw Error::atField(origin, field, "holds a value that is not a finite number");
        }
        if (expression.parameter >= std::ssize(parameterNames)) {
            throw Error::atField(origin, field + ".parameter",
                                 "names parameter " + std::to_string(expression.parameter) +
                                     " of " + std::to_string(parameterNames.size()));
        }
    }
}

bool globMatch(const std::string& pattern, const std::string& text) {
    // Iterative '*' / '?' matcher with backtracking to the last star.
    std::size_t p = 0;
    std::size_t t = 0;
    std::size_t star = std::string::npos;
    std::size_t resume = 0;
    while (t < text.size()) {
        if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) {
            ++p;
            ++t;
        } else if (p < pattern.size() && pattern[p] == '*') {
            star = p++;
            resume = t;
        } else if (star != std::string::npos) {
            p = star + 1;
            t = ++resume;
        } else {
            return false;
        }
    }
    while (p < pattern.size() && pattern[p] == '*') {
        ++p;
    }
    return p == pattern.size();
}

std::vector<int> selectParameters(const FaceModel& face, const std::vector<std::string>& selectors) {
    std::vector<int> chosen;
    std::vector<bool> taken(face.parameters.size(), false);
    if (selectors.empty()) {
        for (int i = 0; i < face.parameterCount(); ++i) {
            if (face.parameters[static_cast<std::size_t>(i)].expressive) {
                chosen.push_back(i);
            }
        }
        return chosen;
    }
    for (const std::string& selector : selectors) {
        bool matched = false;
        for (std::size_t i = 0; i < face.parameters.size(); ++i) {
            if (globMatch(selector, face.parameters[i].name)) {
                matched = true;
                taken[i] = true;
            }
        }
        if (!matched) {
            throw Error::atField(face.sourcePath, "--params",
                                 "'" + selector + "' matches no parameter of face '" +
                                     face.name + "'");
        }
    }
    for (std::size_t i = 0; i < taken.size(); ++i) {
        if (taken[i]) {
            chosen.push_back(static_cast<int>(i));
        }
    }
    return chosen;
}

ExpressionSet extractExpressions(const FaceModel& face, const ExtractionOptions& options,
                                 const ProgressCallback& progress) {
    for (double intensity : options.intensities) {
        if (!std::isfinite(intensity) || intensity == 0.0 || std::abs(intensity) > 1.0) {
            throw Error::atField(face.sourcePath, "intensities",
                                 "intensity " + std::to_string(intensity) +
                                     " must be a non-zero fraction in [-1, 1] of the range");
        }
    }
    const std::vector<int> chosen = selectParameters(face, options.parameters);
    ExpressionSet set;
    set.faceName = face.name;
    for (const Parameter& parameter : face.parameters) {
        set.parameterNames.push_back(parameter.name);
    }
    set.neutral = face.neutral.vertices;
    const Eigen::VectorXd neutralValues = face.neutralValues();
    const double total = static_cast<double>(chosen.size());
    for (std::size_t c = 0; c < chosen.size(); ++c) {
        const int k = chosen[c];
        const Parameter& parameter = face.parameters[static_cast<std::size_t>(k)];
        for (double fraction : options.intensities) {
            // Intensities are fractions of the range on that side of neutral; a side with no
            // range yields no expression (an AU that only goes positive has no negative one).
            const double span = fraction > 0 ? parameter.maximum - parameter.neutral
                                             : parameter.neutral - parameter.minimum;
            if (span <= 0.0) {
                continue;
            }
            Expression expression;
            expression.parameters = neutralValues;
            expression.parameter = k;
            expression.intensity = parameter.neutral + fraction * span;
            expression.parameters[k] = expression.intensity;
            expression.positions = face.deform(expression.parameters);
            set.expressions.push_back(std::move(expression));
        }
        if (!reportProgress(progress, static_cast<double>(c + 1) / total, parameter.name)) {
            throw Cancelled{};
        }
    }
    return set;
}

}  // namespace fm
