# sim-robot: a simulated robot face driver. sim_robot.cpp has no Qt; compiled once, it goes into
# the plugin and into the tests (tests/unit/robot).
add_library(sim_robot_driver OBJECT sim_robot.hpp sim_robot.cpp)
target_include_directories(sim_robot_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sim_robot_driver PUBLIC FaceMap::robot PRIVATE facemap_warnings)
facemap_use_pch(sim_robot_driver engine)
facemap_plugin(sim_robot
  SOURCES sim_robot_plugin.hpp sim_robot_plugin.cpp info.json
  LIBRARIES sim_robot_driver)
