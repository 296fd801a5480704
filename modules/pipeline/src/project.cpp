#include "facemap/pipeline/project.hpp"

namespace fm::pipeline {

void loadProject(const std::filesystem::path& path, Graph& graph) {
    graph.fromJson(io::readJsonDocument(path, kProjectDocument), path.string());
}

void saveProject(const std::filesystem::path& path, const Graph& graph) {
    io::writeJsonDocument(path, kProjectDocument, graph.toJson());
}

}  // namespace fm::pipeline
