# The renderer exists only in GUI builds (it needs VTK).
if(NOT TARGET FaceMap::render)
  return()
endif()
facemap_test(test_render SOURCES test_render.cpp LIBRARIES FaceMap::render FaceMap::io)
# Runs the real bin/facemap with the shipped candide3 plugin.
facemap_test(test_cli_render SOURCES test_cli_render.cpp LIBRARIES FaceMap::render FaceMap::io)
add_dependencies(test_cli_render facemap candide3)

# Nothing we build may pull in Qt 5 (Debian's VTK and QCustomPlot packages bring it along).
set(qt5_checked $<TARGET_FILE:facemap> $<TARGET_FILE:facemap_render>
                $<TARGET_FILE:test_render>)
foreach(target facemap_ui facemap-studio candide3 waters facemap_blendshape_rig)
  if(TARGET ${target})
    list(APPEND qt5_checked $<TARGET_FILE:${target}>)
  endif()
endforeach()
add_test(NAME no_qt5_linked
  COMMAND ${CMAKE_COMMAND} "-DFILES=${qt5_checked}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_qt5.cmake)
set_tests_properties(no_qt5_linked PROPERTIES LABELS unit)
