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

  # The shared PoseSink suite, compiled again with the MAVLink sinks added (needs socat too).
  edgepose_test(contract_mavlink_pose_sink LABEL contract SOURCES contract/mavlink_pose_sink_contract_test.cpp
                DEPS edgepose::hal_mavlink edgepose::hal_mock edgepose::hal_replay edgepose_test_support)
  target_include_directories(contract_mavlink_pose_sink PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contract)
endif()

if(TARGET edgepose_hal_mavlink AND EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_mavlink LABEL alloc SOURCES alloc/mavlink_sink_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::hal_mavlink edgepose::hal_mock edgepose_test_support Eigen3::Eigen)
  target_compile_definitions(alloc_mavlink PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_mavlink PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc ${CMAKE_CURRENT_SOURCE_DIR}/contract)
  target_compile_options(alloc_mavlink PRIVATE -UNDEBUG)
endif()

# libFuzzer target for the parser, in the clang tree that lidar_tests.cmake describes:
#   cmake -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DEDGEPOSE_BUILD_FUZZERS=ON -DEDGEPOSE_BUILD_ALLOC_TESTS=OFF
#   ninja -C build/fuzz fuzz_mavlink_parser && ./build/fuzz/tests/fuzz_mavlink_parser -max_total_time=60
if(EDGEPOSE_BUILD_FUZZERS)
  target_compile_options(edgepose_hal_codec PRIVATE ${fuzz_flags})
  target_link_options(edgepose_hal_codec INTERFACE -fsanitize=address,undefined)
  add_executable(fuzz_mavlink_parser fuzz/mavlink_parser_fuzz.cpp)
  target_link_libraries(fuzz_mavlink_parser PRIVATE edgepose::hal_codec)
  target_compile_options(fuzz_mavlink_parser PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_mavlink_parser PRIVATE -fsanitize=fuzzer,address,undefined)
  edgepose_target_defaults(fuzz_mavlink_parser)
endif()
