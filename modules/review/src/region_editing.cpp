#include "facemap/review/region_editing.hpp"

#include <algorithm>
#include <cmath>

#include "facemap/core/error.hpp"

namespace fm::review {
namespace {

const char* const kOrigin = "labels";

// Distinct, saturated colours that read on the skin tone; the thesis's region colours first.
const RegionColour kPalette[] = {{230, 60, 60},  {60, 110, 230}, {60, 190, 90},   {230, 170, 40},
                                 {170, 70, 200}, {40, 190, 200}, {230, 110, 170}, {130, 90, 50},
                                 {120, 200, 40}, {90, 90, 160}};

Region& existing(RegionSet& regions, const std::string& name) {
    Region* region = regions.find(name);
    if (region == nullptr) {
        throw Error::atField(kOrigin, "regions/" + name, "there is no region '" + name + "'");
    }
    return *region;
}

void checkNewName(const RegionSet& regions, const std::string& name) {
    if (name.empty() || name.find_first_not_of(" \t") == std::string::npos) {
        throw Error::atField(kOrigin, "regions", "a region needs a name");
    }
    if (regions.find(name) != nullptr) {
        throw Error::atField(kOrigin, "regions/" + name,
                             "there is already a region '" + name + "'");
    }
}

void checkVertices(const RegionSet& regions, const std::string& name,
                   const std::vector<int>& vertices) {
    for (int id : vertices) {
        if (id < 0 || (regions.vertexCount > 0 && id >= regions.vertexCount)) {
            throw Error::atField(kOrigin, "regions/" + name + "/vertices",
                                 "vertex id " + std::to_string(id) + " is outside 0.." +
                                     std::to_string(regions.vertexCount - 1));
        }
    }
}

bool shown(const std::vector<bool>& visible, std::size_t id) {
    return visible.empty() || (id < visible.size() && visible[id]);
}

}  // namespace

RegionColour nextRegionColour(const RegionSet& regions) {
    const auto used = [&](const RegionColour& colour) {
        return std::any_of(regions.regions.begin(), regions.regions.end(),
                           [&](const Region& r) { return r.colour == colour; });
    };
    for (const RegionColour& colour : kPalette) {
        if (!used(colour)) {
            return colour;
        }
    }
    // Golden-angle hue steps keep later colours apart from each other.
    const double hue = std::fmod(static_cast<double>(regions.regions.size()) * 137.508, 360.0);
    const double h = hue / 60.0;
    const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h)) {
        case 0:
            r = 1, g = x;
            break;
        case 1:
            r = x, g = 1;
            break;
        case 2:
            g = 1, b = x;
            break;
        case 3:
            g = x, b = 1;
            break;
        case 4:
            r = x, b = 1;
            break;
        default:
            r = 1, b = x;
            break;
    }
    const auto channel = [](double v) {
        return static_cast<std::uint8_t>(40 + std::lround(v * 190));
    };
    return {channel(r), channel(g), channel(b)};
}

Region& addRegion(RegionSet& regions, const std::string& name, const RegionColour& colour) {
    checkNewName(regions, name);
    Region region;
    region.name = name;
    region.colour = colour;
    regions.regions.push_back(std::move(region));
    return regions.regions.back();
}

void renameRegion(RegionSet& regions, const std::string& from, const std::string& to) {
    Region& region = existing(regions, from);
    if (from == to) {
        return;
    }
    checkNewName(regions, to);
    region.name = to;
}

void removeRegion(RegionSet& regions, const std::string& name) {
    existing(regions, name);
    std::erase_if(regions.regions, [&](const Region& r) { return r.name == name; });
}

void setRegionColour(RegionSet& regions, const std::string& name, const RegionColour& colour) {
    existing(regions, name).colour = colour;
}

int addVertices(RegionSet& regions, const std::string& name, const std::vector<int>& vertices) {
    Region& region = existing(regions, name);
    checkVertices(regions, name, vertices);
    const std::size_t before = region.vertices.size();
    region.vertices.insert(region.vertices.end(), vertices.begin(), vertices.end());
    std::sort(region.vertices.begin(), region.vertices.end());
    region.vertices.erase(std::unique(region.vertices.begin(), region.vertices.end()),
                          region.vertices.end());
    return static_cast<int>(region.vertices.size() - before);
}

int removeVertices(RegionSet& regions, const std::string& name, const std::vector<int>& vertices) {
    Region& region = existing(regions, name);
    checkVertices(regions, name, vertices);
    std::vector<int> drop = vertices;
    std::sort(drop.begin(), drop.end());
    const std::size_t before = region.vertices.size();
    std::erase_if(region.vertices,
                  [&](int id) { return std::binary_search(drop.begin(), drop.end(), id); });
    return static_cast<int>(before - region.vertices.size());
}

std::vector<std::string> regionsOfVertex(const RegionSet& regions, int vertex) {
    std::vector<std::string> names;
    for (const Region& region : regions.regions) {
        if (std::binary_search(region.vertices.begin(), region.vertices.end(), vertex)) {
            names.push_back(region.name);
        }
    }
    return names;
}

std::vector<int> verticesInRectangle(const std::vector<Eigen::Vector2d>& projected,
                                     const Eigen::Vector2d& corner,
                                     const Eigen::Vector2d& oppositeCorner,
                                     const std::vector<bool>& visible) {
    const Eigen::Vector2d low = corner.cwiseMin(oppositeCorner);
    const Eigen::Vector2d high = corner.cwiseMax(oppositeCorner);
    std::vector<int> inside;
    for (std::size_t id = 0; id < projected.size(); ++id) {
        const Eigen::Vector2d& p = projected[id];
        if (shown(visible, id) && p.x() >= low.x() && p.x() <= high.x() && p.y() >= low.y() &&
            p.y() <= high.y()) {
            inside.push_back(static_cast<int>(id));
        }
    }
    return inside;
}

std::vector<int> verticesInCircle(const std::vector<Eigen::Vector2d>& projected,
                                  const Eigen::Vector2d& centre, double radius,
                                  const std::vector<bool>& visible) {
    std::vector<int> inside;
    for (std::size_t id = 0; id < projected.size(); ++id) {
        if (shown(visible, id) && (projected[id] - centre).squaredNorm() <= radius * radius) {
            inside.push_back(static_cast<int>(id));
        }
    }
    return inside;
}

}  // namespace fm::review
