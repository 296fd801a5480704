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
# The timeline player (GUI builds; needs a display: CI runs every test under xvfb-run).
if(TARGET FaceMap::ui)
  add_executable(test_retarget_player test_retarget_player.cpp)
  target_link_libraries(test_retarget_player PRIVATE FaceMap::ui FaceMap::retarget FaceMap::plugin
                        Qt6::Test facemap_warnings)
  target_compile_definitions(test_retarget_player PRIVATE
    FACEMAP_RESOURCES="${FACEMAP_RESOURCES}" FACEMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(test_retarget_player PROPERTIES AUTOMOC ON
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_dependencies(test_retarget_player candide3 waters)
  add_test(NAME test_retarget_player COMMAND test_retarget_player)
  set_tests_properties(test_retarget_player PROPERTIES LABELS gui TIMEOUT 180)
endif()
