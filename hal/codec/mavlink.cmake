# SPDX-License-Identifier: Apache-2.0
# MAVLink 2 codec (included from hal/codec/CMakeLists.txt): checksum, messages, framing and
# parser, PoseMsg -> ODOMETRY / VISION_POSITION_ESTIMATE. No I/O; always built.
target_sources(edgepose_hal_codec PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mavlink_crc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mavlink_messages.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mavlink_frame.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mavlink_pose.cpp)
