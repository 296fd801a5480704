# The renderer exists only in GUI builds (it needs VTK).
if(NOT TARGET FaceMap::render)
  return()
endif()
facemap_test(test_render SOURCES test_render.cpp LIBRARIES FaceMap::render FaceMap::io)
# Runs the real bin/facemap with the shipped candide3 plugin.
facemap_test(test_cli_render SOURCES test_cli_render.cpp LIBRARIES FaceMap::render FaceMap::io)
add_dependencies(test_cli_render facemap candide3)
