#include "facemap/fec/mapping_table_io.hpp"

#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"

namespace fm::fec {
namespace {

using nlohmann::json;

// JSON has no infinity: shoulders are written as the strings "-inf" and "inf".
json breakpoint(double x) {
    if (std::isinf(x)) {
        return x < 0 ? "-inf" : "inf";
    }
    return x;
}

double breakpointFrom(const io::JsonReader& r) {
    if (r.raw().is_string()) {
        const std::string text = r.string();
        if (text == "-inf") {
            return -kInfinity;
        }
        if (text == "inf" || text == "+inf") {
            return kInfinity;
        }
        r.fail("expected a number, \"-inf\" or \"inf\"");
    }
    return r.number();
}

json trapezoidToJson(const Trapezoid& t) {
    return json::array({breakpoint(t.a), breakpoint(t.b), breakpoint(t.c), breakpoint(t.d)});
}

Trapezoid trapezoidFrom(const io::JsonReader& r) {
    if (r.size() != 4) {
        r.fail("expected 4 breakpoints [a, b, c, d]");
    }
    return {breakpointFrom(r.at(0)), breakpointFrom(r.at(1)), breakpointFrom(r.at(2)),
            breakpointFrom(r.at(3))};
}

json noiseToJson(const NoiseOptions& n) {
    return {{"relative", n.relative},
            {"floorRelativeToDiagonal", n.floorRelativeToDiagonal},
            {"absoluteFloor", n.absoluteFloor}};
}

NoiseOptions noiseFrom(const io::JsonReader& r) {
    NoiseOptions n;
    if (r.has("relative")) {
        n.relative = r.at("relative").number();
    }
    if (r.has("floorRelativeToDiagonal")) {
        n.floorRelativeToDiagonal = r.at("floorRelativeToDiagonal").number();
    }
    if (r.has("absoluteFloor")) {
        n.absoluteFloor = r.at("absoluteFloor").number();
    }
    return n;
}

json directionToJson(const DirectionParameters& p) {
    json half = json::object();
    for (int k = 0; k < kWeightCount; ++k) {
        half[std::string(kDimensionNames[static_cast<std::size_t>(k)])] =
            p.weights[static_cast<std::size_t>(k)];
    }
    half[std::string(kDimensionNames[kStaticRadiusIndex])] = p.staticRadius;
    half[std::string(kDimensionNames[kDynamicRadiusIndex])] = p.dynamicRadius;
    return half;
}

DirectionParameters directionFrom(const io::JsonReader& r, DirectionParameters p) {
    if (!r.raw().is_object()) {
        r.fail("expected an object of named parameters");
    }
    for (const auto& [key, value] : r.raw().items()) {
        (void)value;
        int index = -1;
        for (int k = 0; k < kDirectionDimensions; ++k) {
            if (kDimensionNames[static_cast<std::size_t>(k)] == key) {
                index = k;
            }
        }
        if (index < 0) {
            r.at(key).fail(
                "is not a mapping parameter (w_left ... w_extreme, r_static, r_dynamic)");
        }
        const double x = r.at(key).number();
        if (index < kWeightCount) {
            p.weights[static_cast<std::size_t>(index)] = x;
        } else if (index == kStaticRadiusIndex) {
            p.staticRadius = x;
        } else {
            p.dynamicRadius = x;
        }
    }
    return p;
}

json expressionToJson(const ExpressionRef& e) {
    json j{{"expression", e.expression}, {"label", e.label}};
    if (!e.parameter.empty()) {
        j["parameter"] = e.parameter;
        j["intensity"] = e.intensity;
    }
    json values = json::object();
    for (const auto& [name, value] : e.values) {
        values[name] = value;
    }
    j["values"] = values;
    return j;
}

ExpressionRef expressionFrom(const io::JsonReader& r) {
    ExpressionRef e;
    e.expression = r.at("expression").integer();
    e.label = r.at("label").string();
    if (r.has("parameter")) {
        e.parameter = r.at("parameter").string();
        e.intensity = r.at("intensity").number();
    }
    const io::JsonReader values = r.at("values");
    if (!values.raw().is_object()) {
        values.fail("expected an object of parameter values");
    }
    for (const auto& [name, value] : values.raw().items()) {
        (void)value;
        e.values.emplace_back(name, values.at(name).number());
    }
    return e;
}

json pairsToJson(const std::vector<MappingPair>& pairs) {
    json list = json::array();
    for (const MappingPair& p : pairs) {
        list.push_back({{"source", expressionToJson(p.source)},
                        {"target", p.target ? expressionToJson(*p.target) : json(nullptr)}});
    }
    return list;
}

std::vector<MappingPair> pairsFrom(const io::JsonReader& r) {
    std::vector<MappingPair> pairs;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const io::JsonReader entry = r.at(i);
        MappingPair p{expressionFrom(entry.at("source")), std::nullopt};
        if (!entry.at("target").raw().is_null()) {
            p.target = expressionFrom(entry.at("target"));
        }
        pairs.push_back(std::move(p));
    }
    return pairs;
}

FitnessParts partsFrom(const io::JsonReader& r) {
    FitnessParts p;
    p.fitness = r.at("fitness").number();
    p.fitMap = r.at("fitMap").number();
    p.fitRestored = r.at("fitRestored").number();
    p.fitLost = r.at("fitLost").number();
    p.fitLostLowerBound = r.at("fitLostLowerBound").number();
    p.m1 = r.at("m1").integer();
    p.m2 = r.at("m2").integer();
    p.nRestored = r.at("nRestored").integer();
    p.nEb = r.at("nEb").integer();
    p.failedForward = r.at("failedForward").integer();
    p.failedBackward = r.at("failedBackward").integer();
    p.vertexErrorMean = r.at("vertexErrorMean").number();
    p.vertexErrorStd = r.at("vertexErrorStd").number();
    return p;
}

std::vector<std::string> stringsFrom(const io::JsonReader& r) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < r.size(); ++i) {
        out.push_back(r.at(i).string());
    }
    return out;
}

// CSV fields: quoted when they hold a comma, a quote or a line break.
std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) {
        return text;
    }
    std::string quoted = "\"";
    for (char c : text) {
        quoted += c;
        if (c == '"') {
            quoted += '"';
        }
    }
    return quoted + "\"";
}

// Shortest text that reads back as the same double.
std::string number(double x) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
    return std::string(buffer, end);
}

}  // namespace

json optionsToJson(const MappingOptions& o) {
    json criteria = json::object();
    for (const auto& [region, criterion] : o.regionCriteria) {
        criteria[region] = std::string(toString(criterion));
    }
    const MembershipOptions& m = o.memberships;
    return {{"sourceNoise", noiseToJson(o.sourceNoise)},
            {"targetNoise", noiseToJson(o.targetNoise)},
            {"distanceNormalisation", std::string(toString(o.distanceNormalisation))},
            {"regionCriteria", criteria},
            {"otherRegionsCriterion", std::string(toString(o.otherRegionsCriterion))},
            {"angleThreshold", o.angleThreshold},
            {"fitMapFailed", std::string(toString(o.fitMapFailed))},
            {"addedMovement", std::string(toString(o.addedMovement))},
            {"memberships",
             {{"left", trapezoidToJson(m.left)},
              {"centre", trapezoidToJson(m.centre)},
              {"right", trapezoidToJson(m.right)},
              {"bottom", trapezoidToJson(m.bottom)},
              {"middle", trapezoidToJson(m.middle)},
              {"top", trapezoidToJson(m.top)},
              {"directionFull", m.directionFull},
              {"directionZero", m.directionZero},
              {"subtle", trapezoidToJson(m.subtle)},
              {"moderate", trapezoidToJson(m.moderate)},
              {"extreme", trapezoidToJson(m.extreme)}}},
            {"clustering",
             {{"squash", o.clustering.squash},
              {"accept", o.clustering.accept},
              {"reject", o.clustering.reject}}}};
}

MappingOptions optionsFromJson(const io::JsonReader& r) {
    MappingOptions o;
    if (r.has("sourceNoise")) {
        o.sourceNoise = noiseFrom(r.at("sourceNoise"));
    }
    if (r.has("targetNoise")) {
        o.targetNoise = noiseFrom(r.at("targetNoise"));
    }
    if (r.has("distanceNormalisation")) {
        const io::JsonReader f = r.at("distanceNormalisation");
        o.distanceNormalisation = distanceNormalisationFromString(f.string(), f.pointer());
    }
    if (r.has("regionCriteria")) {
        const io::JsonReader c = r.at("regionCriteria");
        if (!c.raw().is_object()) {
            c.fail("expected an object: region name -> angle | neutral");
        }
        o.regionCriteria.clear();
        for (const auto& [region, value] : c.raw().items()) {
            (void)value;
            const io::JsonReader f = c.at(region);
            o.regionCriteria[region] = rejectionCriterionFromString(f.string(), f.pointer());
        }
    }
    if (r.has("otherRegionsCriterion")) {
        const io::JsonReader f = r.at("otherRegionsCriterion");
        o.otherRegionsCriterion = rejectionCriterionFromString(f.string(), f.pointer());
    }
    if (r.has("angleThreshold")) {
        o.angleThreshold = r.at("angleThreshold").number();
    }
    if (r.has("fitMapFailed")) {
        const io::JsonReader f = r.at("fitMapFailed");
        o.fitMapFailed = failedMappingCostFromString(f.string(), f.pointer());
    }
    if (r.has("addedMovement")) {
        const io::JsonReader f = r.at("addedMovement");
        o.addedMovement = addedMovementFromString(f.string(), f.pointer());
    }
    if (r.has("memberships")) {
        const io::JsonReader m = r.at("memberships");
        MembershipOptions& t = o.memberships;
        const std::pair<const char*, Trapezoid*> shapes[] = {
            {"left", &t.left},     {"centre", &t.centre},     {"right", &t.right},
            {"bottom", &t.bottom}, {"middle", &t.middle},     {"top", &t.top},
            {"subtle", &t.subtle}, {"moderate", &t.moderate}, {"extreme", &t.extreme}};
        for (const auto& [name, target] : shapes) {
            if (m.has(name)) {
                *target = trapezoidFrom(m.at(name));
            }
        }
        if (m.has("directionFull")) {
            t.directionFull = m.at("directionFull").number();
        }
        if (m.has("directionZero")) {
            t.directionZero = m.at("directionZero").number();
        }
    }
    if (r.has("clustering")) {
        const io::JsonReader c = r.at("clustering");
        if (c.has("squash")) {
            o.clustering.squash = c.at("squash").number();
        }
        if (c.has("accept")) {
            o.clustering.accept = c.at("accept").number();
        }
        if (c.has("reject")) {
            o.clustering.reject = c.at("reject").number();
        }
    }
    return o;
}

json parametersToJson(const MappingParameters& p) {
    const auto position = p.position();
    return {{"forward", directionToJson(p.forward)},
            {"backward", directionToJson(p.backward)},
            {"position", json(std::vector<double>(position.begin(), position.end()))}};
}

MappingParameters parametersFromJson(const io::JsonReader& r) {
    if (r.has("forward") || r.has("backward")) {
        MappingParameters p = MappingParameters::manualDefaults();
        if (r.has("forward")) {
            p.forward = directionFrom(r.at("forward"), p.forward);
        }
        if (r.has("backward")) {
            p.backward = directionFrom(r.at("backward"), p.backward);
        }
        return p;
    }
    const io::JsonReader list = r.at("position");
    if (list.size() != static_cast<std::size_t>(kPositionDimensions)) {
        list.fail("expected 32 numbers (16 forward, 16 backward)");
    }
    std::vector<double> position;
    for (std::size_t k = 0; k < list.size(); ++k) {
        position.push_back(list.at(k).number());
    }
    return MappingParameters::fromPosition(position);
}

void saveMappingParameters(const std::filesystem::path& path, const MappingParameters& p) {
    io::writeJsonDocument(path, kMappingParametersDocument, parametersToJson(p));
}

MappingParameters loadMappingParameters(const std::filesystem::path& path,
                                        const std::string& region) {
    const std::string text = io::readFile(path);
    const json probe = json::parse(text, nullptr, false);
    const std::string origin = path.string();
    if (probe.is_object() && probe.value("format", std::string()) == kMappingTableDocument.format) {
        const MappingTable table = mappingTableFromJson(
            io::parseJsonDocument(text, origin, kMappingTableDocument), origin);
        if (region.empty() && table.regions.size() == 1) {
            return table.regions.front().parameters;
        }
        for (const RegionMapping& r : table.regions) {
            if (r.region == region) {
                return r.parameters;
            }
        }
        throw Error::atField(origin, "/regions",
                             region.empty() ? "holds several regions: name the one to use"
                                            : "has no region '" + region + "'");
    }
    const json body = io::parseJsonDocument(text, origin, kMappingParametersDocument);
    return parametersFromJson(io::JsonReader(body, origin));
}

json fitnessPartsToJson(const FitnessParts& p) {
    return {{"fitness", p.fitness},
            {"fitMap", p.fitMap},
            {"fitRestored", p.fitRestored},
            {"fitLost", p.fitLost},
            {"fitLostLowerBound", p.fitLostLowerBound},
            {"m1", p.m1},
            {"m2", p.m2},
            {"nRestored", p.nRestored},
            {"nEb", p.nEb},
            {"failedForward", p.failedForward},
            {"failedBackward", p.failedBackward},
            {"vertexErrorMean", p.vertexErrorMean},
            {"vertexErrorStd", p.vertexErrorStd},
            {"uniqueMappings", std::to_string(p.m2) + " of " + std::to_string(p.nEb)}};
}

json mappingTableToJson(const MappingTable& t) {
    json regions = json::array();
    for (const RegionMapping& r : t.regions) {
        json failed = json::array();
        for (const MappingPair& p : r.forward) {
            if (!p.target) {
                failed.push_back(p.source.label);
            }
        }
        regions.push_back({{"name", r.region},
                           {"criterion", std::string(toString(r.criterion))},
                           {"parameters", parametersToJson(r.parameters)},
                           {"fitness", fitnessPartsToJson(r.parts)},
                           {"sourceActiveVertices", r.sourceActiveVertices},
                           {"targetActiveVertices", r.targetActiveVertices},
                           {"failedSources", failed},
                           {"forward", pairsToJson(r.forward)},
                           {"backward", pairsToJson(r.backward)}});
    }
    json combined = json::array();
    for (const CombinedMapping& c : t.combined) {
        json target = json::object();
        for (const auto& [name, value] : c.target) {
            target[name] = value;
        }
        combined.push_back(
            {{"source", expressionToJson(c.source)}, {"target", target}, {"regions", c.regions}});
    }
    return {{"source", {{"face", t.sourceFace}, {"parameters", t.sourceParameters}}},
            {"target", {{"face", t.targetFace}, {"parameters", t.targetParameters}}},
            {"options", optionsToJson(t.options)},
            {"regions", regions},
            {"combined", combined}};
}

MappingTable mappingTableFromJson(const json& body, const std::string& origin) {
    const io::JsonReader root(body, origin);
    MappingTable t;
    t.sourceFace = root.at("source").at("face").string();
    t.sourceParameters = stringsFrom(root.at("source").at("parameters"));
    t.targetFace = root.at("target").at("face").string();
    t.targetParameters = stringsFrom(root.at("target").at("parameters"));
    t.options = optionsFromJson(root.at("options"));
    const io::JsonReader regions = root.at("regions");
    for (std::size_t i = 0; i < regions.size(); ++i) {
        const io::JsonReader r = regions.at(i);
        RegionMapping m;
        m.region = r.at("name").string();
        m.criterion =
            rejectionCriterionFromString(r.at("criterion").string(), r.at("criterion").pointer());
        m.parameters = parametersFromJson(r.at("parameters"));
        m.parts = partsFrom(r.at("fitness"));
        m.sourceActiveVertices = r.at("sourceActiveVertices").integer();
        m.targetActiveVertices = r.at("targetActiveVertices").integer();
        m.forward = pairsFrom(r.at("forward"));
        m.backward = pairsFrom(r.at("backward"));
        t.regions.push_back(std::move(m));
    }
    const io::JsonReader combined = root.at("combined");
    for (std::size_t i = 0; i < combined.size(); ++i) {
        const io::JsonReader c = combined.at(i);
        CombinedMapping row;
        row.source = expressionFrom(c.at("source"));
        const io::JsonReader target = c.at("target");
        if (!target.raw().is_object()) {
            target.fail("expected an object of target parameter values");
        }
        for (const auto& [name, value] : target.raw().items()) {
            (void)value;
            row.target.emplace_back(name, target.at(name).number());
        }
        row.regions = stringsFrom(c.at("regions"));
        t.combined.push_back(std::move(row));
    }
    return t;
}

void saveMappingTable(const std::filesystem::path& path, const MappingTable& table) {
    io::writeJsonDocument(path, kMappingTableDocument, mappingTableToJson(table));
}

MappingTable loadMappingTable(const std::filesystem::path& path) {
    return mappingTableFromJson(io::readJsonDocument(path, kMappingTableDocument), path.string());
}

std::string mappingTableToCsv(const MappingTable& t) {
    std::ostringstream out;
    out << "region,direction,source,source_parameter,source_intensity,target,target_parameter,"
           "target_intensity,failed\n";
    auto pairRow = [&](const std::string& region, const char* direction, const MappingPair& p) {
        out << csvField(region) << ',' << direction << ',' << csvField(p.source.label) << ','
            << csvField(p.source.parameter) << ','
            << (p.source.parameter.empty() ? "" : number(p.source.intensity)) << ',';
        if (p.target) {
            out << csvField(p.target->label) << ',' << csvField(p.target->parameter) << ','
                << (p.target->parameter.empty() ? "" : number(p.target->intensity)) << ",0\n";
        } else {
            out << ",,,1\n";
        }
    };
    for (const RegionMapping& r : t.regions) {
        for (const MappingPair& p : r.forward) {
            pairRow(r.region, "forward", p);
        }
        for (const MappingPair& p : r.backward) {
            pairRow(r.region, "backward", p);
        }
    }
    for (const CombinedMapping& c : t.combined) {
        const std::string prefix =
            "combined,forward," + csvField(c.source.label) + ',' + csvField(c.source.parameter) +
            ',' + (c.source.parameter.empty() ? "" : number(c.source.intensity)) + ',';
        if (c.target.empty()) {
            out << prefix << ",,,1\n";
        }
        for (const auto& [name, value] : c.target) {
            out << prefix << ',' << csvField(name) << ',' << number(value) << ",0\n";
        }
    }
    return out.str();
}

void saveMappingTableCsv(const std::filesystem::path& path, const MappingTable& table) {
    io::writeFileAtomically(path, mappingTableToCsv(table));
}

}  // namespace fm::fec
