# SPDX-License-Identifier: Apache-2.0
# Tests of the shared codec pieces (hal/codec/pose_fields); each protocol's golden tests live in
# its own <protocol>_tests.cmake.
edgepose_test(unit_codec_pose_fields LABEL unit SOURCES unit/codec_pose_fields_test.cpp DEPS edgepose::hal_codec)
edgepose_test(unit_codec_modbus_register_map LABEL unit SOURCES unit/codec_modbus_register_map_test.cpp DEPS edgepose::hal_codec)
if(EDGEPOSE_HAVE_LIBMODBUS)
  # libmodbus's float getters are correct (only its setters are not): an independent reader.
  target_link_libraries(unit_codec_modbus_register_map PRIVATE edgepose_dep::libmodbus)
  target_compile_definitions(unit_codec_modbus_register_map PRIVATE EDGEPOSE_TEST_WITH_LIBMODBUS)
endif()
