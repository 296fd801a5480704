# Plugin manager tests: the build's plugin folder, and fixtures that must be refused.
set(FACEMAP_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/plugins-future-api)
add_library(facemap_test_future_api_plugin MODULE
  future_api_plugin/future_api_plugin.hpp future_api_plugin/future_api_plugin.cpp future_api_plugin/info.json)
target_link_libraries(facemap_test_future_api_plugin PRIVATE FaceMap::plugin facemap_warnings)
set_target_properties(facemap_test_future_api_plugin PROPERTIES AUTOMOC ON PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${FACEMAP_TEST_PLUGIN_DIR})

facemap_test(test_plugin_manager SOURCES test_plugin_manager.cpp LIBRARIES FaceMap::plugin)
target_compile_definitions(test_plugin_manager PRIVATE
  FACEMAP_TEST_PLUGIN_DIR="${FACEMAP_TEST_PLUGIN_DIR}")
add_dependencies(test_plugin_manager facemap_test_future_api_plugin candide3)
