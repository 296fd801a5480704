#pragma once
// Small text helpers shared by the line-based parsers (OBJ sets, marker streams).

#include <cstddef>
#include <string_view>
#include <vector>

namespace fm {

// The fields of `line` separated by runs of spaces or tabs; views into `line`.
[[nodiscard]] inline std::vector<std::string_view> splitFields(std::string_view line) {
    std::vector<std::string_view> fields;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) {
            ++i;
        }
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') {
            ++i;
        }
        if (i > start) {
            fields.push_back(line.substr(start, i - start));
        }
    }
    return fields;
}

}  // namespace fm
