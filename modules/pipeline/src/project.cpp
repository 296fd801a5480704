#include "facemap/pipeline/project.hpp"

#include "facemap/core/error.hpp"

namespace fm::pipeline {

namespace {
const char* const kAnnotations = "annotations";
}

nlohmann::json loadProject(const std::filesystem::path& path, Graph& graph) {
    const nlohmann::json document = io::readJsonDocument(path, kProjectDocument);
    nlohmann::json annotations = document.value(kAnnotations, nlohmann::json::object());
    if (!annotations.is_object()) {
        throw Error::atField(path.string(), std::string("/") + kAnnotations, "expected an object");
    }
    // Graph::fromJson clears first: a scratch graph takes the errors, the real one only a
    // document known to load.
    Graph probe(graph.registry());
    probe.fromJson(document, path.string());
    graph.fromJson(document, path.string());
    return annotations;
}

void saveProject(const std::filesystem::path& path, const Graph& graph,
                 const nlohmann::json& annotations) {
    if (!annotations.is_object()) {
        throw Error(path.string() + ": project annotations must be a JSON object");
    }
    nlohmann::json body = graph.toJson();
    if (!annotations.empty()) {
        body[kAnnotations] = annotations;
    }
    io::writeJsonDocument(path, kProjectDocument, std::move(body));
}

}  // namespace fm::pipeline
