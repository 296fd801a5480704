#include "facemap/io/documents.hpp"

#include <algorithm>

#include "facemap/core/error.hpp"

namespace fm::io {

nlohmann::json regionsToJson(const RegionSet& regions) {
    nlohmann::json body;
    body["face"] = regions.faceName;
    body["vertexCount"] = regions.vertexCount;
    body["regions"] = nlohmann::json::array();
    for (const Region& region : regions.regions) {
        body["regions"].push_back({{"name", region.name},
                                   {"colour", {region.colour[0], region.colour[1], region.colour[2]}},
                                   {"vertices", region.vertices}});
    }
    return body;
}

RegionSet regionsFromJson(const nlohmann::json& body, const std::string& origin) {
    const JsonReader root(body, origin);
    RegionSet set;
    set.faceName = root.at("face").string();
    set.vertexCount = root.at("vertexCount").integer();
    const JsonReader list = root.at("regions");
    for (std::size_t r = 0; r < list.size(); ++r) {
        const JsonReader entry = list.at(r);
        Region region;
        region.name = entry.at("name").string();
        const JsonReader colour = entry.at("colour");
        if (colour.size() != 3) {
            colour.fail("expected three values 0..255");
        }
        for (std::size_t c = 0; c < 3; ++c) {
            const int value = colour.at(c).integer();
            if (value < 0 || value > 255) {
                colour.at(c).fail("colour component must be 0..255");
            }
            region.colour[c] = static_cast<std::uint8_t>(value);
        }
        const JsonReader vertices = entry.at("vertices");
        for (std::size_t v = 0; v < vertices.size(); ++v) {
            region.vertices.push_back(vertices.at(v).integer());
        }
        set.regions.push_back(std::move(region));
    }
    set.normalise(origin);
    return set;
}

RegionSet loadRegions(const std::filesystem::path& path) {
    return regionsFromJson(readJsonDocument(path, kRegionsDocument), path.string());
}

void saveRegions(const std::filesystem::path& path, const RegionSet& regions) {
    writeJsonDocument(path, kRegionsDocument, regionsToJson(regions));
}

namespace {
nlohmann::json rowsToJson(const Positions& positions) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < positions.rows(); ++i) {
        rows.push_back({positions(i, 0), positions(i, 1), positions(i, 2)});
    }
    return rows;
}

Positions rowsFromJson(const JsonReader& rows) {
    Positions positions(static_cast<Eigen::Index>(rows.size()), 3);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const JsonReader row = rows.at(i);
        if (row.size() != 3) {
            row.fail("expected [x, y, z]");
        }
        for (std::size_t c = 0; c < 3; ++c) {
            positions(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
                row.at(c).number();
        }
    }
    return positions;
}
}  // namespace

nlohmann::json expressionSetToJson(const ExpressionSet& set) {
    nlohmann::json body;
    body["face"] = set.faceName;
    body["parameters"] = set.parameterNames;
    body["neutral"] = rowsToJson(set.neutral);
    if (set.measurementNoise > 0.0) {
        body["measurementNoise"] = set.measurementNoise;
    }
    body["expressions"] = nlohmann::json::array();
    for (const Expression& expression : set.expressions) {
        nlohmann::json entry;
        entry["parameter"] = expression.parameter >= 0
                                 ? nlohmann::json(set.parameterNames[static_cast<std::size_t>(
                                       expression.parameter)])
                                 : nlohmann::json(nullptr);
        entry["intensity"] = expression.intensity;
        entry["values"] = std::vector<double>(expression.parameters.data(),
                                              expression.parameters.data() +
                                                  expression.parameters.size());
        entry["positions"] = rowsToJson(expression.positions);
        body["expressions"].push_back(std::move(entry));
    }
    return body;
}

ExpressionSet expressionSetFromJson(const nlohmann::json& body, const std::string& origin) {
    const JsonReader root(body, origin);
    ExpressionSet set;
    set.faceName = root.at("face").string();
    const JsonReader names = root.at("parameters");
    for (std::size_t i = 0; i < names.size(); ++i) {
        set.parameterNames.push_back(names.at(i).string());
    }
    set.neutral = rowsFromJson(root.at("neutral"));
    if (root.has("measurementNoise")) {
        set.measurementNoise = root.at("measurementNoise").number();
    }
    const JsonReader list = root.at("expressions");
    for (std::size_t e = 0; e < list.size(); ++e) {
        const JsonReader entry = list.at(e);
        Expression expression;
        const JsonReader parameter = entry.at("parameter");
        if (!parameter.raw().is_null()) {
            const std::string name = parameter.string();
            const auto found = std::find(set.parameterNames.begin(), set.parameterNames.end(), name);
            if (found == set.parameterNames.end()) {
                parameter.fail("names '" + name + "', which is not in /parameters");
            }
            expression.parameter = static_cast<int>(found - set.parameterNames.begin());
        }
        expression.intensity = entry.at("intensity").number();
        const JsonReader values = entry.at("values");
        expression.parameters.resize(static_cast<Eigen::Index>(values.size()));
        for (std::size_t i = 0; i < values.size(); ++i) {
            expression.parameters[static_cast<Eigen::Index>(i)] = values.at(i).number();
        }
        expression.positions = rowsFromJson(entry.at("positions"));
        set.expressions.push_back(std::move(expression));
    }
    set.validate(origin);
    return set;
}

ExpressionSet loadExpressionSet(const std::filesystem::path& path) {
    return expressionSetFromJson(readJsonDocument(path, kExpressionSetDocument), path.string());
}

void saveExpressionSet(const std::filesystem::path& path, const ExpressionSet& set) {
    writeJsonDocument(path, kExpressionSetDocument, expressionSetToJson(set));
}

}  // namespace fm::io
