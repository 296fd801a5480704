#include "facemap/core/region.hpp"

#include <algorithm>
#include <set>
#include <utility>

#include "facemap/core/error.hpp"

namespace fm {

const Region* RegionSet::find(const std::string& name) const {
    for (const Region& region : regions) {
        if (region.name == name) {
            return &region;
        }
    }
    return nullptr;
}

Region* RegionSet::find(const std::string& name) {
    return const_cast<Region*>(std::as_const(*this).find(name));
}

void RegionSet::normalise(const std::string& origin) {
    std::set<std::string> names;
    for (Region& region : regions) {
        if (region.name.empty()) {
            throw Error::atField(origin, "regions", "a region has no name");
        }
        if (!names.insert(region.name).second) {
            throw Error::atField(origin, "regions/" + region.name,
                                 "two regions are named '" + region.name + "'");
        }
        std::sort(region.vertices.begin(), region.vertices.end());
        region.vertices.erase(std::unique(region.vertices.begin(), region.vertices.end()),
                              region.vertices.end());
        for (int id : region.vertices) {
            if (id < 0 || (vertexCount > 0 && id >= vertexCount)) {
                throw Error::atField(origin, "regions/" + region.name + "/vertices",
                                     "vertex id " + std::to_string(id) + " is outside 0.." +
                                         std::to_string(vertexCount - 1));
            }
        }
    }
}

std::vector<Region> defaultRegionTemplates() {
    return {
        {"mouth", {139, 0, 0}, {}},        {"jaw", {0, 160, 0}, {}},
        {"left_eye", {30, 80, 230}, {}},   {"right_eye", {230, 210, 0}, {}},
        {"left_eyebrow", {0, 210, 230}, {}}, {"right_eyebrow", {150, 60, 200}, {}},
    };
}

}  // namespace fm
