#pragma once
// The project's own JSON documents: region labels and expression sets.

#include <filesystem>

#include "facemap/core/expression.hpp"
#include "facemap/core/region.hpp"
#include "facemap/io/json_document.hpp"

namespace fm::io {

inline const DocumentType kRegionsDocument{"facemap.regions", 1};
inline const DocumentType kExpressionSetDocument{"facemap.expression-set", 1};

[[nodiscard]] RegionSet loadRegions(const std::filesystem::path& path);
void saveRegions(const std::filesystem::path& path, const RegionSet& regions);
[[nodiscard]] nlohmann::json regionsToJson(const RegionSet& regions);
[[nodiscard]] RegionSet regionsFromJson(const nlohmann::json& body, const std::string& origin);

[[nodiscard]] ExpressionSet loadExpressionSet(const std::filesystem::path& path);
void saveExpressionSet(const std::filesystem::path& path, const ExpressionSet& set);
[[nodiscard]] nlohmann::json expressionSetToJson(const ExpressionSet& set);
[[nodiscard]] ExpressionSet expressionSetFromJson(const nlohmann::json& body,
                                                  const std::string& origin);

}  // namespace fm::io
