# The renderer exists only in GUI builds (it needs VTK).
if(NOT TARGET FaceMap::render)
  return()
endif()
facemap_test(test_render SOURCES test_render.cpp LIBRARIES FaceMap::render FaceMap::io)
