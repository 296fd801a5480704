# facemap-studio: the Qt 6 desktop studio over the pipeline (issue 5).
add_executable(facemap-studio main.cpp)
target_compile_definitions(facemap-studio PRIVATE FACEMAP_VERSION="${PROJECT_VERSION}")
target_link_libraries(facemap-studio PRIVATE FaceMap::ui FaceMap::pipeline FaceMap::plugin
                      Qt6::Widgets facemap_warnings)
install(TARGETS facemap-studio RUNTIME DESTINATION bin)
