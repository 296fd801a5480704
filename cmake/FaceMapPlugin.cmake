# facemap_plugin(name SOURCES ... [LIBRARIES ...]) for plugins built out of tree: a MODULE
# library with Qt's moc, linked to FaceMap::plugin, named <name>.so in the build folder.
# Point FACEMAP_PLUGIN_PATH at that folder, or install it into <prefix>/lib/facemap/plugins.
if(NOT COMMAND facemap_plugin)
  function(facemap_plugin name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
    add_library(${name} MODULE ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE FaceMap::plugin ${ARG_LIBRARIES})
    target_compile_features(${name} PRIVATE cxx_std_20)
    set_target_properties(${name} PROPERTIES AUTOMOC ON PREFIX "")
    install(TARGETS ${name} LIBRARY DESTINATION lib/facemap/plugins)
  endfunction()
endif()
