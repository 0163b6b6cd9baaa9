// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations after start() for the Modbus transports: ModbusTcpServer's poll() and
// register calls while a libmodbus client reads from another thread, ModbusTcpClient's reads,
// writes and poll() against that server, and the validator refusing bad frames. One test
// expects allocations (libmodbus's context in configure()), to show the counter sees libmodbus.
#include <gtest/gtest.h>
#include <modbus/modbus.h>

#include <array>
#include <atomic>
#include <thread>

#include "alloc_counter.hpp"
#include "edgepose/hal/modbus/modbus_request.hpp"
#include "edgepose/hal/modbus/modbus_rtu_server.hpp"
#include "edgepose/hal/modbus/modbus_tcp_client.hpp"
#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#include "modbus_test_peer.hpp"

namespace edgepose::test {
namespace {

using hal::modbus::ModbusTcpClient;
using hal::modbus::ModbusTcpServer;

constexpr int kCycles = 200;

ModbusTcpServer::Config server_config() {
  ModbusTcpServer::Config c;
  c.port = 0;
  c.register_count = 128;
  c.writable_first = 100;
  c.writable_count = 8;
  return c;
}

TEST(ModbusAllocations, TcpServerPollWhileAPeerReads) {
  ModbusTcpServer server(server_config());
  ASSERT_TRUE(server.configure() && server.start());
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> peer_reads{0};
  std::atomic<bool> peer_ok{true};
  // The peer: a libmodbus client reading 40 registers in a loop (set up before the scope).
  modbus_t* peer = modbus_new_tcp("127.0.0.1", server.bound_port());
  ASSERT_NE(peer, nullptr);
  std::thread peer_thread([&] {
    if (modbus_connect(peer) != 0) {
      peer_ok = false;
      return;
    }
    std::array<std::uint16_t, 40> regs{};
    while (!stop) {
      if (modbus_read_registers(peer, 0, 40, regs.data()) != 40) peer_ok = false;
      ++peer_reads;
    }
    modbus_close(peer);
  });
  std::array<std::uint16_t, 40> pose{};
  for (int i = 0; i < 50 && peer_reads < 5; ++i) ASSERT_TRUE(server.poll(10'000'000));  // warm-up
  {
    AllocationScope scope(false);
    for (int i = 0; i < kCycles; ++i) {
      pose.fill(static_cast<std::uint16_t>(i));
      ASSERT_TRUE(server.write_registers(0, pose));
      ASSERT_TRUE(server.poll(1'000'000));
      ASSERT_TRUE(server.read_registers(100, std::span(pose).first(8)));
    }
    EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  }
  stop = true;
  for (int i = 0; i < 10; ++i) (void)server.poll(1'000'000);  // let the peer's last request finish
  peer_thread.join();
  modbus_free(peer);
  EXPECT_TRUE(peer_ok);
  EXPECT_GT(server.stats().peer_requests, 10U);
}

TEST(ModbusAllocations, TcpClientReadWritePoll) {
  auto config = server_config();
  config.writable_first = 0;  // the client writes the pose block
  config.writable_count = 40;
  ModbusTcpServer server(config);
  ASSERT_TRUE(server.configure() && server.start());
  std::atomic<bool> stop{false};
  std::thread service([&] {
    while (!stop) (void)server.poll(2'000'000);
  });
  ModbusTcpClient::Config c;
  c.port = server.bound_port();
  c.register_count = 128;
  ModbusTcpClient client(c);
  ASSERT_TRUE(client.configure() && client.start());
  std::array<std::uint16_t, 40> pose{};
  for (int i = 0; i < 3; ++i) {  // warm-up
    const auto w = client.write_registers(0, pose);
    ASSERT_TRUE(w) << w.error().message();
    ASSERT_TRUE(client.read_registers(0, pose));
  }
  {
    AllocationScope scope(false);
    for (int i = 0; i < kCycles; ++i) {
      pose.fill(static_cast<std::uint16_t>(i));
      ASSERT_TRUE(client.write_registers(0, pose));
      ASSERT_TRUE(client.read_registers(0, pose));
      ASSERT_EQ(pose[39], static_cast<std::uint16_t>(i));
      ASSERT_TRUE(client.poll(0));
    }
    EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  }
  stop = true;
  service.join();
}

TEST(ModbusAllocations, RtuServerPollWhileAMasterReadsOverAPty) {
  modbus::PtyPair pty;
  hal::modbus::ModbusRtuServer::Config c;
  c.device = pty.server_end();
  c.register_count = 64;
  hal::modbus::ModbusRtuServer server(c);
  ASSERT_TRUE(server.configure() && server.start());
  modbus_t* master = modbus_new_rtu(pty.peer_end().c_str(), 19200, 'E', 8, 1);
  ASSERT_NE(master, nullptr);
  ASSERT_EQ(modbus_set_slave(master, 1), 0);
  ASSERT_EQ(modbus_connect(master), 0);
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> answered{0};
  std::thread master_thread([&] {
    std::array<std::uint16_t, 40> regs{};
    while (!stop) {
      if (modbus_read_registers(master, 0, 40, regs.data()) == 40) ++answered;
    }
  });
  for (int i = 0; i < 100 && answered < 3; ++i) (void)server.poll(10'000'000);  // warm-up
  std::array<std::uint16_t, 40> pose{};
  {
    AllocationScope scope(false);
    for (int i = 0; i < 50; ++i) {
      ASSERT_TRUE(server.write_registers(0, pose));
      ASSERT_TRUE(server.poll(10'000'000));
    }
    EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  }
  stop = true;
  for (int i = 0; i < 20; ++i) (void)server.poll(10'000'000);
  master_thread.join();
  modbus_close(master);
  modbus_free(master);
  EXPECT_GT(answered.load(), 10U);
}

TEST(ModbusAllocations, RefusingBadFramesDoesNotAllocate) {
  constexpr hal::modbus::BankLayout layout{64, 10, 4, 1};
  const std::array<std::uint8_t, 12> bad_unit{0, 1, 0, 0, 0, 6, 9, 0x03, 0, 0, 0, 1};
  const std::array<std::uint8_t, 8> bad_crc{0x01, 0x03, 0x00, 0x00, 0x00, 0x01, 0x84, 0x0B};
  AllocationScope scope(false);
  for (int i = 0; i < kCycles; ++i) {
    ASSERT_EQ(hal::modbus::check_tcp_adu(bad_unit, layout).verdict, hal::modbus::Verdict::drop);
    ASSERT_EQ(hal::modbus::check_rtu_adu(bad_crc, layout).verdict, hal::modbus::Verdict::drop);
  }
  EXPECT_EQ(scope.counted().total(), 0U);
}

TEST(ModbusAllocations, TheCounterSeesLibmodbusAllocateItsContext) {
  ModbusTcpClient::Config c;
  c.port = 1;  // nothing listens: only configure() matters here
  ModbusTcpClient client(c);
  AllocationScope scope(false);
  ASSERT_TRUE(client.configure());  // allocation boundary: modbus_new_tcp
  EXPECT_GT(scope.counted().mallocs, 0U);
}

}  // namespace
}  // namespace edgepose::test
