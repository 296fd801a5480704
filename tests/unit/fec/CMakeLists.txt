facemap_test(test_fec_membership SOURCES test_membership.cpp LIBRARIES FaceMap::fec)
facemap_test(test_fec_subclust SOURCES test_subclust.cpp LIBRARIES FaceMap::fec)
facemap_test(test_fec_mapping SOURCES test_mapping.cpp LIBRARIES FaceMap::fec)
