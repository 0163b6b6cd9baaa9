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
