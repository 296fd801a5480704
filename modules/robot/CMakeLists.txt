# Robot faces (issue 7): the driver interface, the safety layer (limits, speed, time-outs),
# recording of measured expression sets, and the Pololu Maestro byte protocol. No Qt: the
# plugins that talk to hardware (QtSerialPort) live under plugins/.
facemap_library(facemap_robot
  SOURCES src/clock.cpp src/safe_robot.cpp src/recording.cpp src/maestro_protocol.cpp
          src/measured_deformer.cpp src/playback.cpp src/tracker_stream.cpp src/pipe_line_source.cpp
  PUBLIC FaceMap::core)
add_library(FaceMap::robot ALIAS facemap_robot)
