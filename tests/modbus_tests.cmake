# SPDX-License-Identifier: Apache-2.0
# Modbus transport tests, included from tests/CMakeLists.txt: the request validator and register
# bank (unit), raw-socket failure classes and the ModbusLink contract against ModbusTcpServer
# (contract), real peers mbpoll / pymodbus / socat (integration), allocation proofs (alloc),
# a libFuzzer target (EDGEPOSE_BUILD_FUZZERS, clang) and a throughput benchmark
# (EDGEPOSE_BUILD_MODBUS_BENCH, label bench).
find_package(Threads REQUIRED)

edgepose_test(unit_modbus LABEL unit
              SOURCES unit/modbus_request_test.cpp unit/modbus_register_bank_test.cpp
              DEPS edgepose::hal_modbus Threads::Threads)

# Helpers shared by the socket, peer and alloc tests.
add_library(edgepose_modbus_test_peer STATIC ${CMAKE_CURRENT_SOURCE_DIR}/unit/modbus_test_peer.cpp)
target_include_directories(edgepose_modbus_test_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(edgepose_modbus_test_peer PUBLIC edgepose::hal Threads::Threads)
edgepose_target_defaults(edgepose_modbus_test_peer)

edgepose_test(contract_modbus_tcp_server LABEL contract
              SOURCES contract/modbus_tcp_server_contract_test.cpp contract/modbus_tcp_link_contract_test.cpp
              DEPS edgepose::hal_modbus edgepose::hal_mock edgepose_modbus_test_peer)
target_include_directories(contract_modbus_tcp_server PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contract)
if(EDGEPOSE_HAVE_LIBMODBUS)
  target_link_libraries(contract_modbus_tcp_server PRIVATE edgepose::hal_libmodbus)
  target_compile_definitions(contract_modbus_tcp_server PRIVATE EDGEPOSE_HAVE_LIBMODBUS=1)
endif()

if(EDGEPOSE_HAVE_LIBMODBUS)
  # Real peers: mbpoll, socat and /usr/bin/python3 with python3-pymodbus (tools/setup packages).
  edgepose_test(integration_modbus_transport LABEL integration SOURCES integration/modbus_transport_test.cpp
                DEPS edgepose::hal_libmodbus edgepose_modbus_test_peer)
endif()

if(EDGEPOSE_BUILD_ALLOC_TESTS AND EDGEPOSE_HAVE_LIBMODBUS)
  edgepose_test(alloc_modbus LABEL alloc SOURCES alloc/modbus_transport_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::hal_libmodbus edgepose_dep::libmodbus edgepose_modbus_test_peer Eigen3::Eigen)
  target_compile_definitions(alloc_modbus PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_modbus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_modbus PRIVATE -UNDEBUG)
endif()

# libFuzzer target for the validator (clang; same tree as the lidar fuzzers):
#   cmake -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DEDGEPOSE_BUILD_FUZZERS=ON -DEDGEPOSE_BUILD_ALLOC_TESTS=OFF
#   ninja -C build/fuzz fuzz_modbus_request && ./build/fuzz/tests/fuzz_modbus_request -max_total_time=60
if(EDGEPOSE_BUILD_FUZZERS)
  set(modbus_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  target_compile_options(edgepose_hal_modbus PRIVATE ${modbus_fuzz_flags})
  target_link_options(edgepose_hal_modbus INTERFACE -fsanitize=address,undefined)
  add_executable(fuzz_modbus_request fuzz/modbus_request_fuzz.cpp)
  target_link_libraries(fuzz_modbus_request PRIVATE edgepose::hal_modbus)
  target_compile_options(fuzz_modbus_request PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_modbus_request PRIVATE -fsanitize=fuzzer,address,undefined)
  edgepose_target_defaults(fuzz_modbus_request)
endif()

# Throughput benchmark (label bench, off by default): ctest -L bench after
#   cmake --preset host-sim -DEDGEPOSE_BUILD_MODBUS_BENCH=ON && ninja -C build/host-sim bench_modbus_server
option(EDGEPOSE_BUILD_MODBUS_BENCH "Build the Modbus server and robot-cell benchmarks (label bench; needs libmodbus)" OFF)
if(EDGEPOSE_BUILD_MODBUS_BENCH AND EDGEPOSE_HAVE_LIBMODBUS)
  add_executable(bench_modbus_server bench/modbus_server_bench.cpp)
  target_link_libraries(bench_modbus_server PRIVATE edgepose::hal_modbus edgepose_dep::libmodbus Threads::Threads)
  edgepose_target_defaults(bench_modbus_server)
  add_test(NAME bench_modbus_server COMMAND bench_modbus_server 5)
  set_tests_properties(bench_modbus_server PROPERTIES LABELS bench TIMEOUT 60)
  # The whole cell path a PLC sees, with a pymodbus server as the peer for the ratio.
  add_executable(bench_robot_cell bench/robot_cell_bench.cpp)
  target_link_libraries(bench_robot_cell PRIVATE edgepose::runtime edgepose_modbus_test_peer edgepose_dep::libmodbus Threads::Threads)
  target_compile_definitions(bench_robot_cell PRIVATE EDGEPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  edgepose_target_defaults(bench_robot_cell)
  add_test(NAME bench_robot_cell COMMAND bench_robot_cell 5)
  set_tests_properties(bench_robot_cell PROPERTIES LABELS bench TIMEOUT 60)
endif()
