# SPDX-License-Identifier: Apache-2.0
# CAN transports: CAN-over-UDP and the CAN pose sink (always built: host-sim's CAN path), and
# SocketCanBus on a Linux CAN_RAW socket when EDGEPOSE_WITH_SOCKETCAN resolves on.
set(socketcan_sources src/can_error_frame.cpp src/udp_can_bus.cpp src/can_pose_sink.cpp)
if(EDGEPOSE_HAVE_SOCKETCAN)
  list(APPEND socketcan_sources src/socket_can_bus.cpp)
  edgepose_backend_note(SOCKETCAN "SocketCanBus (hal_socketcan)")
endif()
edgepose_library(hal_socketcan SOURCES ${socketcan_sources} PUBLIC_DEPS edgepose::hal edgepose::hal_codec)
if(EDGEPOSE_HAVE_SOCKETCAN)
  target_compile_definitions(edgepose_hal_socketcan PUBLIC EDGEPOSE_HAVE_SOCKETCAN=1)
endif()
