# The pipeline as a node graph: model, evaluator, project files, node kinds. No Qt in its
# headers; faces load through the plugin manager (QtCore) behind node_kinds.cpp.
facemap_library(facemap_pipeline
  SOURCES src/graph.cpp src/evaluator.cpp src/node_kinds.cpp src/mapping_node_kinds.cpp src/robot_node_kinds.cpp
          src/project.cpp src/overrides.cpp src/export_report.cpp
  PUBLIC FaceMap::core FaceMap::io FaceMap::fec FaceMap::training nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE FaceMap::plugin FaceMap::fec_io)
add_library(FaceMap::pipeline ALIAS facemap_pipeline)
# The Retarget clip node (issue 8).
target_sources(facemap_pipeline PRIVATE src/retarget_node_kinds.cpp)
target_link_libraries(facemap_pipeline PRIVATE FaceMap::retarget)
