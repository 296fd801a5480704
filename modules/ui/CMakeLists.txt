# Widgets: the VTK viewport bridge, the node editor, plots, labelling and review views.
# Every .cpp under src/ belongs to the library, so helpers adding widgets touch no list here.
file(GLOB FACEMAP_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/include/facemap/ui/*.hpp)
if(NOT FACEMAP_UI_SOURCES)
  return()
endif()
facemap_library(facemap_ui
  SOURCES ${FACEMAP_UI_SOURCES}
  PUBLIC Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets FaceMap::core FaceMap::pipeline
  PRIVATE FaceMap::io ${VTK_LIBRARIES} QCustomPlotQt6::QCustomPlotQt6 OpenGL::GL)
if(TARGET FaceMap::render)
  target_link_libraries(facemap_ui PUBLIC FaceMap::render)
endif()
# Labelling and review widgets: their logic and pictures (modules/review, added after ui).
target_link_libraries(facemap_ui PUBLIC FaceMap::review_images)
target_compile_definitions(facemap_ui PRIVATE QCUSTOMPLOT_USE_LIBRARY)
set_target_properties(facemap_ui PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS facemap_ui MODULES ${VTK_LIBRARIES})
add_library(FaceMap::ui ALIAS facemap_ui)
# The retarget timeline player (issue 8).
target_link_libraries(facemap_ui PUBLIC FaceMap::retarget PRIVATE FaceMap::plugin)
# The Robot dock (issue 7): its header names robot actuators.
target_link_libraries(facemap_ui PUBLIC FaceMap::robot)
