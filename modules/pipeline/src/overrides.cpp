#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/pipeline/mapping_values.hpp"

namespace fm::pipeline {
namespace {

std::string trim(const std::string& text) {
    const auto first = text.find_first_not_of(" \t");
    const auto last = text.find_last_not_of(" \t");
    return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
}

std::string shortestNumber(double value) {
    char buffer[32];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
        if (std::strtod(buffer, nullptr) == value) {
            break;
        }
    }
    return buffer;
}

}  // namespace

std::string formatOverride(const Override& entry) {
    std::string line = entry.label + " ->";
    for (std::size_t i = 0; i < entry.values.size(); ++i) {
        line += (i == 0 ? " " : ", ") + entry.values[i].first + "=" +
                shortestNumber(entry.values[i].second);
    }
    return line;
}

std::vector<std::pair<std::string, double>> parseOverrideValues(const std::string& text,
                                                                const std::string& origin,
                                                                const std::string& field) {
    std::vector<std::pair<std::string, double>> values;
    std::stringstream rest(text);
    std::string item;
    while (std::getline(rest, item, ',')) {
        item = trim(item);
        if (item.empty()) {
            continue;
        }
        const auto equals = item.find('=');
        const std::string name = trim(item.substr(0, equals));
        const std::string number = equals == std::string::npos ? "" : trim(item.substr(equals + 1));
        char* end = nullptr;
        const double value = std::strtod(number.c_str(), &end);
        if (name.empty() || number.empty() || *end != '\0' || !std::isfinite(value)) {
            throw Error::atField(origin, field, "'" + item + "' is not parameter=number");
        }
        values.emplace_back(name, value);
    }
    return values;
}

Override parseOverride(const std::string& line, const std::string& origin,
                       const std::string& field) {
    const auto arrow = line.find("->");
    if (arrow == std::string::npos) {
        throw Error::atField(origin, field,
                             "expected 'source label -> parameter=value, ...', got '" + line + "'");
    }
    return {trim(line.substr(0, arrow)),
            parseOverrideValues(line.substr(arrow + 2), origin, field)};
}

std::string overrideLabel(const std::string& line) {
    return trim(line.substr(0, line.find("->")));
}

}  // namespace fm::pipeline
