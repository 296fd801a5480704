# serial-servo: Pololu Maestro servo controllers over QtSerialPort, optionally paired with an
# external marker tracker (TCP via QtNetwork, or a serial port). Built when Qt 6's
# SerialPort module is installed (packaging/setup-debian.sh installs it).
find_package(Qt6 QUIET COMPONENTS SerialPort Network)
if(NOT TARGET Qt6::SerialPort OR NOT TARGET Qt6::Network)
  message(STATUS "serial-servo plugin skipped: Qt6 SerialPort or Network not found")
  return()
endif()
# The driver is compiled once, for the plugin and the tests (tests/unit/robot).
add_library(serial_servo_driver OBJECT maestro_driver.hpp maestro_driver.cpp tracker_link.hpp
            tracker_link.cpp)
target_include_directories(serial_servo_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(serial_servo_driver PUBLIC FaceMap::robot Qt6::SerialPort Qt6::Network
                      PRIVATE facemap_warnings)
facemap_use_pch(serial_servo_driver engine)
facemap_plugin(serial_servo
  SOURCES serial_servo_plugin.hpp serial_servo_plugin.cpp info.json
  LIBRARIES serial_servo_driver)
