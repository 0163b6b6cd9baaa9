// SPDX-License-Identifier: Apache-2.0
// The shared ModbusLink contract (tests/contract/modbus_link_contract_test.cpp) run against
// ModbusTcpServer and (with libmodbus) ModbusTcpClient talking to a local ModbusTcpServer that
// stands in for the PLC. That suite lives in an anonymous namespace of its own .cpp, so this
// file includes it (which also re-runs its mock cases here) and adds the instantiations.
#include "modbus_link_contract_test.cpp"  // NOLINT(bugprone-suspicious-include)

#include <atomic>
#include <thread>

#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#ifdef EDGEPOSE_HAVE_LIBMODBUS
#include "edgepose/hal/modbus/modbus_tcp_client.hpp"
#endif

namespace edgepose::contract {
namespace {

#ifdef EDGEPOSE_HAVE_LIBMODBUS
// The PLC for the client case: 256 registers, all writable by peers, served for the whole run.
struct LocalPlc {
  hal::modbus::ModbusTcpServer server{[] {
    hal::modbus::ModbusTcpServer::Config c;
    c.port = 0;
    c.register_count = 256;
    c.writable_count = 256;
    return c;
  }()};
  std::atomic<bool> stop{false};
  std::thread service;
  LocalPlc() {
    if (server.configure() && server.start()) {
      service = std::thread([this] {
        while (!stop) (void)server.poll(5'000'000);
      });
    }
  }
  ~LocalPlc() {
    stop = true;
    if (service.joinable()) service.join();
  }
};

std::unique_ptr<ModbusLink> make_client() {
  static LocalPlc plc;
  hal::modbus::ModbusTcpClient::Config c;
  c.port = plc.server.bound_port();
  c.register_count = 256;
  return std::make_unique<hal::modbus::ModbusTcpClient>(c);
}

INSTANTIATE_TEST_SUITE_P(Client, ModbusLinkContract, ::testing::Values(LinkCase{"tcp_client", make_client}),
                         [](const auto& param_info) { return param_info.param.name; });
#endif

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
