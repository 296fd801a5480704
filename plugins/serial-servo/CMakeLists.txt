# serial-servo: Pololu Maestro servo controllers over QtSerialPort, optionally paired with an
# external marker tracker (TCP via QtNetwork, or a serial port). Built when Qt 6's
# SerialPort module is installed (packaging/setup-debian.sh installs it).
find_package(Qt6 QUIET COMPONENTS SerialPort Network)
if(NOT TARGET Qt6::SerialPort OR NOT TARGET Qt6::Network)
  message(STATUS "serial-servo plugin skipped: Qt6 SerialPort or Network not found")
  return()
endif()
facemap_plugin(serial_servo
  SOURCES maestro_driver.hpp maestro_driver.cpp serial_servo_plugin.hpp serial_servo_plugin.cpp
          tracker_link.hpp tracker_link.cpp info.json
  LIBRARIES FaceMap::robot Qt6::SerialPort Qt6::Network)
