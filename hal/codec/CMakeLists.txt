# SPDX-License-Identifier: Apache-2.0
# Bus codecs: pure functions from a PoseMsg to bytes and registers and back, golden-tested.
# Each protocol adds its sources from its own file: modbus.cmake, can.cmake, mavlink.cmake.
edgepose_library(hal_codec SOURCES src/pose_fields.cpp PUBLIC_DEPS edgepose::core)
foreach(protocol modbus can mavlink)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${protocol}.cmake OPTIONAL)
endforeach()
