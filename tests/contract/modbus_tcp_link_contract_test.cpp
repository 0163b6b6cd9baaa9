// SPDX-License-Identifier: Apache-2.0
// The shared ModbusLink contract (tests/contract/modbus_link_contract_test.cpp) run against
// ModbusTcpServer. That suite lives in an anonymous namespace of its own .cpp, so this file
// includes it (which also re-runs its mock cases here) and adds one instantiation.
#include "modbus_link_contract_test.cpp"  // NOLINT(bugprone-suspicious-include)

#include "edgepose/hal/modbus/modbus_tcp_server.hpp"

namespace edgepose::contract {
namespace {

INSTANTIATE_TEST_SUITE_P(Transports, ModbusLinkContract,
                         ::testing::Values(LinkCase{"tcp_server", [] {
                           hal::modbus::ModbusTcpServer::Config c;
                           c.port = 0;
                           c.register_count = 256;
                           return std::make_unique<hal::modbus::ModbusTcpServer>(c);
                         }}),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace edgepose::contract
