# SPDX-License-Identifier: Apache-2.0
# CAN tests, included from tests/CMakeLists.txt: codec golden vectors and the DBC check (unit).
edgepose_test(unit_can_codec LABEL unit SOURCES unit/can_pose_codec_test.cpp unit/can_dbc_test.cpp
              DEPS edgepose::hal_codec)
