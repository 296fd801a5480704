# Robot faces: the safety layer, recording, the simulated robot, the Maestro protocol and
# the serial-servo driver against a simulated Maestro on a pseudo-terminal.
set(sim_robot_dir ${CMAKE_SOURCE_DIR}/plugins/sim-robot)
facemap_test(test_robot
  SOURCES test_safe_robot.cpp test_recording.cpp test_maestro_protocol.cpp test_marker_stream.cpp
  LIBRARIES sim_robot_driver FaceMap::robot FaceMap::fec FaceMap::io nlohmann_json::nlohmann_json)

facemap_test(test_robot_plugins SOURCES test_robot_plugins.cpp
  LIBRARIES FaceMap::plugin FaceMap::io)
target_include_directories(test_robot_plugins PRIVATE ${sim_robot_dir})
add_dependencies(test_robot_plugins sim_robot)

if(TARGET serial_servo)
  find_package(Qt6 REQUIRED COMPONENTS SerialPort Network)
  facemap_test(test_serial_servo
    SOURCES test_serial_servo.cpp maestro_simulator.cpp
    LIBRARIES serial_servo_driver FaceMap::robot Qt6::SerialPort Qt6::Network
              nlohmann_json::nlohmann_json)
  # A servo face recorded through a simulated tracking program over TCP; the CLI test in it
  # runs the built facemap with the serial-servo plugin.
  facemap_test(test_serial_servo_tracker
    SOURCES test_serial_servo_tracker.cpp maestro_simulator.cpp marker_stream_server.cpp
    LIBRARIES serial_servo_driver FaceMap::robot FaceMap::io Qt6::SerialPort Qt6::Network
              nlohmann_json::nlohmann_json)
  add_dependencies(test_serial_servo_tracker facemap serial_servo)
endif()

# Command-line tests of robot faces (same runner as tests/cli).
function(facemap_robot_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT;OUTPUT" "ARGS" ${ARGN})
  list(JOIN ARG_ARGS "|" joined)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:facemap>|${joined}"
            -DEXPECTED_EXIT=${ARG_EXIT} "-DEXPECTED_OUTPUT=${ARG_OUTPUT}"
            -P ${CMAKE_SOURCE_DIR}/tests/cli/expect_exit.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
endfunction()
# The whole pipeline candide3 -> sim-robot: the robot's expressions recorded with noise.
facemap_robot_cli_test(robot_run_candide3_to_sim_robot EXIT 0
  OUTPUT "pipeline finished: 10 nodes, 0 failed"
  ARGS run ${FACEMAP_RESOURCES}/pipelines/candide3-to-sim-robot.fmproj -q
       -o ${CMAKE_CURRENT_BINARY_DIR}/run-sim-robot)
facemap_robot_cli_test(robot_plugins_lists_drivers EXIT 0
  OUTPUT "sim-robot 1.0.0 (robot-driver)" ARGS plugins)
facemap_robot_cli_test(example_face_loads EXIT 0 OUTPUT "vertices:   4"
  ARGS info ${CMAKE_SOURCE_DIR}/plugins/example-face/pyramid.exface)

# Plugin authors: install into a temporary prefix, build the template out of tree, load it.
add_test(NAME install.example_face_out_of_tree
  COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/out-of-tree
          "-DHOST_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DHOST_LINKER_FLAGS=${CMAKE_SHARED_LINKER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin.cmake)
# The longest test starts first (COST); packaging, not memory safety: release stage only (slow).
set_tests_properties(install.example_face_out_of_tree PROPERTIES LABELS "install;slow" TIMEOUT 900
                     COST 100)

# Playback of the run's lookup table on a robot with a tighter jaw than it was recorded with,
# and recording on its own.
set_tests_properties(cli.robot_run_candide3_to_sim_robot PROPERTIES FIXTURES_SETUP sim_robot_table)
facemap_robot_cli_test(robot_play_table_within_limits EXIT 0
  OUTPUT "AUV11_jaw_drop@1 -> jaw_open=10; reached jaw_open=10; clamped to the limits: jaw_open"
  ARGS robot play ${CMAKE_CURRENT_BINARY_DIR}/run-sim-robot/mapping.json --driver sim-robot
       --config "{\"limits\": {\"jaw_open\": [0, 10]}, \"noise\": 0}" -e AUV11_jaw_drop@1 --hold 0)
set_tests_properties(cli.robot_play_table_within_limits PROPERTIES FIXTURES_REQUIRED sim_robot_table)
facemap_robot_cli_test(robot_play_whole_table EXIT 0 OUTPUT "back at neutral"
  ARGS robot play ${CMAKE_CURRENT_BINARY_DIR}/run-sim-robot/mapping.json --hold 0)
set_tests_properties(cli.robot_play_whole_table PROPERTIES FIXTURES_REQUIRED sim_robot_table)
facemap_robot_cli_test(robot_record EXIT 0 OUTPUT "recorded 8 expressions of sim-robot in 9 poses (302 markers)"
  ARGS robot record --driver sim-robot --actuators "brow_raise_*" -o ${CMAKE_CURRENT_BINARY_DIR}/sim-robot-brows.json)
facemap_robot_cli_test(robot_unknown_driver EXIT 1 OUTPUT "no robot-driver plugin 'no-such-robot'"
  ARGS robot record --driver no-such-robot -o ${CMAKE_CURRENT_BINARY_DIR}/never.json)
facemap_robot_cli_test(robot_serial_servo_cannot_record EXIT 1 OUTPUT "cannot open the serial port"
  ARGS robot record --driver serial-servo
       --config "{\"port\": \"/dev/no-such-maestro\", \"channels\": [{\"channel\": 0, \"name\": \"jaw_open\", \"min_us\": 1200, \"max_us\": 1800, \"max_speed_us_per_s\": 400}]}"
       -o ${CMAKE_CURRENT_BINARY_DIR}/never.json)
