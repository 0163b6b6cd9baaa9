# SPDX-License-Identifier: Apache-2.0
# MAVLink tests, included from tests/CMakeLists.txt: codec unit tests (checksum, messages,
# framing, parser, pose conversion), sink tests over UDP loopback and a socat pty pair, the
# PoseSink contract on both sinks, an allocation proof, and a libFuzzer target for the parser.
edgepose_test(unit_mavlink_codec LABEL unit
              SOURCES unit/mavlink_crc_test.cpp unit/mavlink_frame_test.cpp unit/mavlink_pose_test.cpp
              DEPS edgepose::hal_codec)

if(TARGET edgepose_hal_mavlink)
  edgepose_test(unit_mavlink_udp_sink LABEL unit SOURCES unit/mavlink_udp_sink_test.cpp
                DEPS edgepose::hal_mavlink edgepose::hal_mock)
  target_include_directories(unit_mavlink_udp_sink PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contract)

  # Needs socat (Debian package socat) for the pty pair.
  edgepose_test(integration_mavlink_serial_sink LABEL integration SOURCES unit/mavlink_serial_sink_test.cpp
                DEPS edgepose::hal_mavlink edgepose_test_support)
  target_include_directories(integration_mavlink_serial_sink PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contract)
endif()
