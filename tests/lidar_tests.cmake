# SPDX-License-Identifier: Apache-2.0
# Lidar HAL tests, included from tests/CMakeLists.txt: unit (decoders, assembler, pcap reader,
# sources on the real captures), the ScanSource contract for the pcap and UDP backends (label
# contract), allocation proofs (label alloc), and libFuzzer targets (clang, off by default).
find_package(Threads REQUIRED)

# Hand-built packets, pcap files and a UDP sender shared by the lidar tests.
add_library(edgepose_lidar_test_packets STATIC ${CMAKE_CURRENT_SOURCE_DIR}/unit/lidar_test_packets.cpp)
target_include_directories(edgepose_lidar_test_packets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(edgepose_lidar_test_packets PUBLIC edgepose::hal_lidar Threads::Threads)
edgepose_target_defaults(edgepose_lidar_test_packets)

edgepose_test(unit_lidar LABEL unit
              SOURCES unit/lidar_velodyne_decoder_test.cpp unit/lidar_ouster_decoder_test.cpp
                      unit/lidar_sweep_assembler_test.cpp unit/lidar_pcap_reader_test.cpp
                      unit/lidar_pcap_scan_source_test.cpp
              DEPS edgepose::hal_lidar edgepose_lidar_test_packets edgepose_test_support)

edgepose_test(contract_lidar_scan_source LABEL contract SOURCES contract/lidar_scan_source_contract_test.cpp
              DEPS edgepose::hal_lidar edgepose_lidar_test_packets edgepose_test_support)
target_include_directories(contract_lidar_scan_source PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contract)

if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_lidar LABEL alloc SOURCES alloc/lidar_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::hal_lidar edgepose_lidar_test_packets edgepose_test_support Eigen3::Eigen)
  target_compile_definitions(alloc_lidar PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_lidar PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_lidar PRIVATE -UNDEBUG)
endif()

# libFuzzer targets: one per decoder and the pcap reader. Build in a separate clang tree:
#   cmake -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DEDGEPOSE_BUILD_FUZZERS=ON -DEDGEPOSE_BUILD_ALLOC_TESTS=OFF
#   ./build/fuzz/tests/fuzz_velodyne_decoder -max_total_time=60
option(EDGEPOSE_BUILD_FUZZERS "Build the lidar libFuzzer targets in tests/fuzz (clang only)" OFF)
if(EDGEPOSE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EDGEPOSE_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  target_compile_options(edgepose_hal_lidar PRIVATE ${fuzz_flags})
  target_link_options(edgepose_hal_lidar INTERFACE -fsanitize=address,undefined)
  foreach(target velodyne_decoder ouster_decoder pcap_reader)
    add_executable(fuzz_${target} fuzz/${target}_fuzz.cpp)
    target_link_libraries(fuzz_${target} PRIVATE edgepose::hal_lidar)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    edgepose_target_defaults(fuzz_${target})
  endforeach()
endif()
