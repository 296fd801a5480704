#pragma once
// Regions (thesis 3.3): named, unordered vertex sets with a display colour.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fm {

struct Region {
    std::string name;
    std::array<std::uint8_t, 3> colour{200, 200, 200};
    std::vector<int> vertices;  // sorted, unique
};

struct RegionSet {
    std::string faceName;
    int vertexCount = 0;  // of the face the labels were made on, checked on use
    std::vector<Region> regions;

    [[nodiscard]] const Region* find(const std::string& name) const;
    [[nodiscard]] Region* find(const std::string& name);
    // Sorts and de-duplicates vertex ids; throws fm::Error naming the region and id if an id
    // is outside [0, vertexCount) or two regions share a name.
    void normalise(const std::string& origin);
};

// The default region names (ALGORITHM.md §1), with the thesis's colours (3.3).
[[nodiscard]] std::vector<Region> defaultRegionTemplates();

}  // namespace fm
