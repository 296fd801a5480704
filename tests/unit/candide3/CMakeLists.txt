facemap_test(test_candide3 SOURCES test_candide3.cpp LIBRARIES FaceMap::io)
