# VTK scenes of faces, offscreen snapshots through an EGL context of our own. No Qt.
# VTK is private: the public headers only forward-declare vtkRenderer.
facemap_library(facemap_render
  SOURCES src/colour.cpp src/orientation.cpp src/face_scene.cpp src/offscreen.cpp
          src/image.cpp
  PUBLIC FaceMap::core
  PRIVATE FaceMap::io ${VTK_LIBRARIES} OpenGL::EGL)
vtk_module_autoinit(TARGETS facemap_render MODULES ${VTK_LIBRARIES})
add_library(FaceMap::render ALIAS facemap_render)
