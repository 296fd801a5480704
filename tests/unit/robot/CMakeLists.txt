# Robot faces: the safety layer, recording, the simulated robot, the Maestro protocol and
# the serial-servo driver against a simulated Maestro on a pseudo-terminal.
set(sim_robot_dir ${CMAKE_SOURCE_DIR}/plugins/sim-robot)
facemap_test(test_robot
  SOURCES test_safe_robot.cpp test_recording.cpp test_maestro_protocol.cpp
          ${sim_robot_dir}/sim_robot.cpp
  LIBRARIES FaceMap::robot FaceMap::fec FaceMap::io nlohmann_json::nlohmann_json)
target_include_directories(test_robot PRIVATE ${sim_robot_dir})

facemap_test(test_robot_plugins SOURCES test_robot_plugins.cpp
  LIBRARIES FaceMap::plugin FaceMap::io)
target_include_directories(test_robot_plugins PRIVATE ${sim_robot_dir})
add_dependencies(test_robot_plugins sim_robot)

if(TARGET serial_servo)
  facemap_test(test_serial_servo
    SOURCES test_serial_servo.cpp maestro_simulator.cpp
            ${CMAKE_SOURCE_DIR}/plugins/serial-servo/maestro_driver.cpp
    LIBRARIES FaceMap::robot Qt6::SerialPort nlohmann_json::nlohmann_json)
  target_include_directories(test_serial_servo PRIVATE ${CMAKE_SOURCE_DIR}/plugins/serial-servo)
endif()
