add_executable(facemap main.cpp cli_context.cpp
  cmd_info.cpp cmd_extract.cpp cmd_plugins.cpp)
target_compile_definitions(facemap PRIVATE FACEMAP_VERSION="${PROJECT_VERSION}")
target_link_libraries(facemap PRIVATE FaceMap::plugin FaceMap::io CLI11::CLI11 facemap_warnings)
facemap_use_pch(facemap engine)  # -fPIC as the libraries are: Qt asks it of its users
# The mapping engine: facemap cluster, facemap map.
target_sources(facemap PRIVATE cmd_cluster.cpp cmd_map.cpp)
target_link_libraries(facemap PRIVATE FaceMap::fec_io)
# PSO training: facemap train, facemap experiment.
target_sources(facemap PRIVATE cmd_train.cpp training_support.cpp)
target_sources(facemap PRIVATE cmd_experiment.cpp)
if(TARGET FaceMap::report)  # PNG charts of the experiments: GUI builds only
  target_link_libraries(facemap PRIVATE FaceMap::report)
  target_compile_definitions(facemap PRIVATE FACEMAP_HAVE_REPORT)
endif()
target_link_libraries(facemap PRIVATE FaceMap::training)
# `facemap render` needs VTK, so it exists only in GUI builds.
if(TARGET FaceMap::render)
  target_sources(facemap PRIVATE cmd_render.cpp)
  target_link_libraries(facemap PRIVATE FaceMap::render)
  target_compile_definitions(facemap PRIVATE FACEMAP_HAVE_RENDER)
endif()
if(TARGET FaceMap::review_images)  # facemap report: report.html with renders and charts
  target_sources(facemap PRIVATE cmd_report.cpp)
  target_link_libraries(facemap PRIVATE FaceMap::review_images)
  target_compile_definitions(facemap PRIVATE FACEMAP_HAVE_REVIEW_IMAGES)
endif()
install(TARGETS facemap RUNTIME DESTINATION bin)
# facemap run: the studio's pipeline files, headless.
target_sources(facemap PRIVATE cmd_run.cpp)
target_link_libraries(facemap PRIVATE FaceMap::pipeline)
# facemap robot record|play: robot faces through their driver plugins.
target_sources(facemap PRIVATE cmd_robot.cpp)
# facemap retarget: whole animations through a mapping table.
target_sources(facemap PRIVATE cmd_retarget.cpp cmd_retarget_map.cpp)
target_link_libraries(facemap PRIVATE FaceMap::retarget)
