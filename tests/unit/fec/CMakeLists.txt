facemap_test(test_fec_membership SOURCES test_membership.cpp LIBRARIES FaceMap::fec)
facemap_test(test_fec_subclust SOURCES test_subclust.cpp LIBRARIES FaceMap::fec)
facemap_test(test_fec_mapping SOURCES test_mapping.cpp LIBRARIES FaceMap::fec)
# On the shipped faces, through their plugins.
facemap_test(test_fec_faces SOURCES test_faces.cpp LIBRARIES FaceMap::fec FaceMap::plugin)
add_dependencies(test_fec_faces candide3 waters)
facemap_test(test_fec_mapping_table SOURCES test_mapping_table.cpp LIBRARIES FaceMap::fec_io)
# The real bin/facemap with the shipped plugins.
facemap_test(test_fec_cli SOURCES test_cli_fec.cpp LIBRARIES FaceMap::fec_io)
add_dependencies(test_fec_cli facemap candide3 waters)
facemap_test(test_fec_allocation SOURCES test_allocation.cpp LIBRARIES FaceMap::fec)
# It replaces operator new/delete with malloc/free, which GCC then sees as mismatched.
target_compile_options(test_fec_allocation PRIVATE -Wno-mismatched-new-delete)
