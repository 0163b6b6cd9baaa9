# SPDX-License-Identifier: Apache-2.0
# CAN pose codec (frames <-> PoseMsg) and the DBC reader that checks it against docs/edgepose.dbc.
# Included from hal/codec/CMakeLists.txt. The frames are hal::CanFrame, so the codec sees the HAL
# interface headers (no backend).
target_sources(edgepose_hal_codec PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/can_pose_codec.cpp
                                          ${CMAKE_CURRENT_SOURCE_DIR}/src/dbc_file.cpp)
target_link_libraries(edgepose_hal_codec PUBLIC edgepose::hal)
