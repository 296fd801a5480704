facemap_test(test_pipeline_graph SOURCES test_graph.cpp LIBRARIES FaceMap::pipeline)
