# SPDX-License-Identifier: Apache-2.0
# Tests of the shared codec pieces (hal/codec/pose_fields); each protocol's golden tests live in
# its own <protocol>_tests.cmake.
edgepose_test(unit_codec_pose_fields LABEL unit SOURCES unit/codec_pose_fields_test.cpp DEPS edgepose::hal_codec)
