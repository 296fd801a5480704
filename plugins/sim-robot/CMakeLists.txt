# sim-robot: a simulated robot face driver. sim_robot.cpp has no Qt; the tests build it in.
facemap_plugin(sim_robot
  SOURCES sim_robot.hpp sim_robot.cpp sim_robot_plugin.hpp sim_robot_plugin.cpp info.json
  LIBRARIES FaceMap::robot)
