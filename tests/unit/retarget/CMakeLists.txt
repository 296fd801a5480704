facemap_test(test_retarget SOURCES test_retargeter.cpp LIBRARIES FaceMap::retarget)
facemap_test(test_retarget_clips SOURCES test_clips.cpp LIBRARIES FaceMap::retarget)
# On the shipped faces, through their plugins.
facemap_test(test_retarget_faces SOURCES test_retarget_faces.cpp
  LIBRARIES FaceMap::retarget FaceMap::plugin)
add_dependencies(test_retarget_faces candide3 waters)
facemap_test(test_retarget_selection SOURCES test_selection.cpp
  LIBRARIES FaceMap::retarget FaceMap::plugin)
add_dependencies(test_retarget_selection candide3 waters)
facemap_test(test_retarget_node SOURCES test_retarget_node.cpp
  LIBRARIES FaceMap::retarget FaceMap::pipeline FaceMap::plugin)
add_dependencies(test_retarget_node candide3 waters)
# The real bin/facemap with the shipped plugins.
facemap_test(test_retarget_cli SOURCES test_retarget_cli.cpp
  LIBRARIES FaceMap::retarget FaceMap::plugin)
add_dependencies(test_retarget_cli facemap candide3 waters)
