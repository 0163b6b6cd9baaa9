# SPDX-License-Identifier: Apache-2.0
# Scripted fakes and recorders for every interface; always built.
edgepose_library(hal_mock
  SOURCES src/mock_script.cpp src/mock_scan_source.cpp src/mock_frame_source.cpp
          src/mock_rgbd_source.cpp src/mock_pose_sink.cpp src/mock_can_bus.cpp
          src/mock_modbus_link.cpp src/mock_clock.cpp
  PUBLIC_DEPS edgepose::hal)
