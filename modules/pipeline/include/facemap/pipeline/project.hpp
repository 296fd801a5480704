#pragma once
// Project files (.fmproj): a versioned JSON document holding the pipeline graph. The one place
// that reads and writes them: the CLI, the studio and its autosave all come through here.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "facemap/io/json_document.hpp"
#include "facemap/pipeline/graph.hpp"

namespace fm::pipeline {

inline const io::DocumentType kProjectDocument{"facemap.project", 1};

// Replaces `graph` with the file's pipeline; errors name the file and the field, and leave
// `graph` as it was. Returns the annotations saved with it (an empty object when none).
nlohmann::json loadProject(const std::filesystem::path& path, Graph& graph);
// Atomic: a crash leaves the old file or the new one. `annotations` (an object) is kept
// beside the pipeline for the caller, e.g. which project an autosave recovers.
void saveProject(const std::filesystem::path& path, const Graph& graph,
                 const nlohmann::json& annotations = nlohmann::json::object());

}  // namespace fm::pipeline
