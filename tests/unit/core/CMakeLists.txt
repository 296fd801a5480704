facemap_test(test_core SOURCES test_core.cpp LIBRARIES FaceMap::core)
