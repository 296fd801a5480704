# serial-servo: Pololu Maestro servo controllers over QtSerialPort. Built when Qt 6's
# SerialPort module is installed (packaging/setup-debian.sh installs it).
find_package(Qt6 QUIET COMPONENTS SerialPort)
if(NOT TARGET Qt6::SerialPort)
  message(STATUS "serial-servo plugin skipped: Qt6 SerialPort not found")
  return()
endif()
facemap_plugin(serial_servo
  SOURCES maestro_driver.hpp maestro_driver.cpp serial_servo_plugin.hpp serial_servo_plugin.cpp
          info.json
  LIBRARIES FaceMap::robot Qt6::SerialPort)
