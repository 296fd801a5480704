#pragma once
// Project files (.fmproj): a versioned JSON document holding the pipeline graph.

#include <filesystem>

#include "facemap/io/json_document.hpp"
#include "facemap/pipeline/graph.hpp"

namespace fm::pipeline {

inline const io::DocumentType kProjectDocument{"facemap.project", 1};

// Replaces `graph` with the file's pipeline; errors name the file and the field.
void loadProject(const std::filesystem::path& path, Graph& graph);
// Atomic: a crash leaves the old file or the new one.
void saveProject(const std::filesystem::path& path, const Graph& graph);

}  // namespace fm::pipeline
