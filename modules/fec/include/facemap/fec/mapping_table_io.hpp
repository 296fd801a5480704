#pragma once
// Documents of the mapping (FaceMap::fec_io; the engine itself knows no JSON):
//   facemap.mapping-table       the result: per region the pairs, options, the 32 parameters
//                               used and every fitness part; the combined whole-face table
//   facemap.mapping-parameters  a parameter set (forward and backward halves, by name)
// plus a CSV export of the table.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "facemap/fec/mapping_table.hpp"
#include "facemap/io/json_document.hpp"

namespace fm::fec {

inline const io::DocumentType kMappingTableDocument{"facemap.mapping-table", 1};
inline const io::DocumentType kMappingParametersDocument{"facemap.mapping-parameters", 1};

[[nodiscard]] nlohmann::json optionsToJson(const MappingOptions& options);
[[nodiscard]] MappingOptions optionsFromJson(const io::JsonReader& json);

[[nodiscard]] nlohmann::json parametersToJson(const MappingParameters& parameters);
// Reads {"forward": {name: value}, "backward": {...}} (missing names keep the manual
// defaults) or {"position": [32 numbers]}.
[[nodiscard]] MappingParameters parametersFromJson(const io::JsonReader& json);
void saveMappingParameters(const std::filesystem::path& path, const MappingParameters& parameters);
// A mapping-parameters document, or a mapping-table document (the parameters of `region`, or
// of its only region when `region` is empty).
[[nodiscard]] MappingParameters loadMappingParameters(const std::filesystem::path& path,
                                                      const std::string& region = {});

[[nodiscard]] nlohmann::json fitnessPartsToJson(const FitnessParts& parts);
[[nodiscard]] nlohmann::json mappingTableToJson(const MappingTable& table);
[[nodiscard]] MappingTable mappingTableFromJson(const nlohmann::json& body,
                                                const std::string& origin);
void saveMappingTable(const std::filesystem::path& path, const MappingTable& table);
[[nodiscard]] MappingTable loadMappingTable(const std::filesystem::path& path);

// One row per pair: region,direction,source,source_parameter,source_intensity,target,
// target_parameter,target_intensity,failed; the combined table follows with region
// "combined" and one row per target parameter value.
[[nodiscard]] std::string mappingTableToCsv(const MappingTable& table);
void saveMappingTableCsv(const std::filesystem::path& path, const MappingTable& table);

}  // namespace fm::fec
