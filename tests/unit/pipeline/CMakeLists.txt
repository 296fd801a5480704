facemap_test(test_pipeline_graph SOURCES test_graph.cpp LIBRARIES FaceMap::pipeline)
facemap_test(test_pipeline_node_kinds SOURCES test_node_kinds.cpp
             LIBRARIES FaceMap::pipeline FaceMap::plugin)
if(TARGET candide3)
  add_dependencies(test_pipeline_node_kinds candide3)
endif()
facemap_test(test_pipeline_overrides SOURCES test_overrides.cpp LIBRARIES FaceMap::pipeline)
