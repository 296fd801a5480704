# Plugin interfaces and the plugin manager. QtCore only (QPluginLoader, JSON metadata).
facemap_library(facemap_plugin
  SOURCES src/plugin_manager.cpp
          include/facemap/plugin/face_model_plugin.hpp
          include/facemap/plugin/plugin_manager.hpp
          include/facemap/plugin/robot_driver_plugin.hpp
  PUBLIC FaceMap::core FaceMap::io FaceMap::robot Qt6::Core)
set_target_properties(facemap_plugin PROPERTIES AUTOMOC ON)
add_library(FaceMap::plugin ALIAS facemap_plugin)

# A face-model or robot-driver plugin: a MODULE library that lands in lib/facemap/plugins.
function(facemap_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  facemap_use_pch(${name} engine)
  target_link_libraries(${name} PRIVATE FaceMap::plugin ${ARG_LIBRARIES} facemap_warnings)
  set_target_properties(${name} PROPERTIES AUTOMOC ON
    LIBRARY_OUTPUT_DIRECTORY ${FACEMAP_PLUGIN_OUTPUT_DIR} PREFIX ""
    INSTALL_RPATH "$ORIGIN/../..")
  install(TARGETS ${name} LIBRARY DESTINATION lib/facemap/plugins)
endfunction()
