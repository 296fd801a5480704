add_executable(facemap main.cpp cli_context.cpp
  cmd_info.cpp cmd_extract.cpp cmd_plugins.cpp)
target_compile_definitions(facemap PRIVATE FACEMAP_VERSION="${PROJECT_VERSION}")
target_link_libraries(facemap PRIVATE FaceMap::plugin FaceMap::io CLI11::CLI11 facemap_warnings)
install(TARGETS facemap RUNTIME DESTINATION bin)
