# SPDX-License-Identifier: Apache-2.0
# MAVLink 2 pose output over UDP and serial (POSIX sockets and termios, no vendor library).
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  message(STATUS "edgepose: hal/mavlink needs Linux (sockets, termios): not built")
  return()
endif()
edgepose_library(hal_mavlink
  SOURCES src/udp_channel.cpp src/serial_channel.cpp src/mavlink_pose_sink.cpp
  PUBLIC_DEPS edgepose::hal edgepose::hal_codec)
