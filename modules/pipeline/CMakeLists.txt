# The pipeline as a node graph: model, evaluator, project files, node kinds. No Qt.
facemap_library(facemap_pipeline
  SOURCES src/graph.cpp src/evaluator.cpp
  PUBLIC FaceMap::core nlohmann_json::nlohmann_json Threads::Threads)
add_library(FaceMap::pipeline ALIAS facemap_pipeline)
