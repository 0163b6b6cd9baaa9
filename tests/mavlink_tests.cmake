# SPDX-License-Identifier: Apache-2.0
# MAVLink tests, included from tests/CMakeLists.txt: codec unit tests (checksum, messages,
# framing, parser, pose conversion), sink tests over UDP loopback and a socat pty pair, the
# PoseSink contract on both sinks, an allocation proof, and a libFuzzer target for the parser.
edgepose_test(unit_mavlink_codec LABEL unit
              SOURCES unit/mavlink_crc_test.cpp unit/mavlink_frame_test.cpp unit/mavlink_pose_test.cpp
              DEPS edgepose::hal_codec)
