// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations per publish and per service round of the runner's cell outputs: the
// Modbus cell (on the mock bank and on the real TCP server with a peer reading it) and the
// CAN output over CAN-over-UDP.
#include <gtest/gtest.h>

#include <array>

#include "alloc_counter.hpp"
#include "can_output.hpp"
#include "edgepose/hal/mock/mock_clock.hpp"
#include "edgepose/hal/mock/mock_modbus_link.hpp"
#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#include "edgepose/hal/socketcan/udp_can_bus.hpp"
#include "modbus_cell_sink.hpp"
#include "modbus_test_peer.hpp"

namespace edgepose::test {
namespace {

constexpr int kCycles = 200;

core::PoseMsg moving_pose(int i) {
  core::PoseMsg p;
  p.status = i % 7 == 0 ? core::PoseStatus::lost : core::PoseStatus::ok;
  p.T_parent_child.translation() = Eigen::Vector3d(0.01 * i, 0.2, -0.3);
  p.T_parent_child.linear() = Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.latency_ns = 1'000'000;
  return p;
}

// Publishes and services `cycles` times while the mock clock moves 5 ms a round (commands,
// heartbeats and the age watchdog all run), peer writes toggling the trigger on the way.
void cycle_cell(tools::ModbusCellSink& cell, hal::mock::MockClock& clock, hal::mock::MockModbusLink* peer, int cycles) {
  for (int i = 0; i < cycles; ++i) {
    clock.advance_ns(5'000'000);
    if (peer != nullptr) {
      const std::array<std::uint16_t, 2> cmd = {static_cast<std::uint16_t>(i & 1), static_cast<std::uint16_t>(i)};
      ASSERT_TRUE(peer->peer_write(codec::reg::kControl, cmd));
    }
    ASSERT_TRUE(cell.publish(moving_pose(i)));
    ASSERT_TRUE(cell.service(0));
  }
}

TEST(CellOutputAllocations, ModbusCellOnTheMockBankInBothModes) {
  for (const bool triggered : {false, true}) {
    hal::mock::MockClock clock(1'000'000'000);
    auto link = std::make_unique<hal::mock::MockModbusLink>(hal::mock::MockModbusLink::Config{256});
    hal::mock::MockModbusLink* peer = link.get();
    tools::ModbusCellConfig config;
    config.triggered = triggered;
    config.map.format = codec::NumberFormat::int32;
    config.map.position_decimals = 3;
    tools::ModbusCellSink cell(std::move(link), config, clock);
    ASSERT_TRUE(cell.configure() && cell.start());
    cycle_cell(cell, clock, peer, 10);
    AllocationScope scope;
    cycle_cell(cell, clock, peer, kCycles);
    EXPECT_EQ(scope.counted().total(), 0U) << (triggered ? "triggered" : "continuous");
  }
}

TEST(CellOutputAllocations, ModbusCellOnTheTcpServerWithAPeerReading) {
  hal::SteadyClock clock;
  hal::modbus::ModbusTcpServer::Config server;
  server.port = 0;
  server.register_count = 64;
  server.writable_count = codec::reg::kCommandCount;
  auto link = std::make_unique<hal::modbus::ModbusTcpServer>(server);
  hal::modbus::ModbusTcpServer* tcp = link.get();
  tools::ModbusCellSink cell(std::move(link), {}, clock);
  ASSERT_TRUE(cell.configure() && cell.start());
  // A raw peer reading the whole map (FC03, 52 registers) between rounds.
  modbus::RawClient peer(tcp->bound_port());
  const modbus::Bytes read_map = modbus::tcp_adu(1, {0x03, 0x00, 0x00, 0x00, 52});
  auto round = [&](int i) {
    peer.send(read_map);
    ASSERT_TRUE(cell.publish(moving_pose(i)));
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(cell.service(1'000'000));
  };
  for (int i = 0; i < 10; ++i) round(i);
  std::uint64_t served = tcp->stats().peer_requests;
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) round(i);
  EXPECT_EQ(scope.counted().total(), 0U);
  EXPECT_GE(tcp->stats().peer_requests - served, static_cast<std::uint64_t>(kCycles) / 2) << "the peer was served";
}

TEST(CellOutputAllocations, CanOutputOverUdp) {
  hal::mock::MockClock clock(1'000'000'000);
  hal::socketcan::UdpCanBus::Config receiver_config;
  hal::socketcan::UdpCanBus receiver(receiver_config);
  ASSERT_TRUE(receiver.configure() && receiver.start());
  hal::socketcan::UdpCanBus::Config bus;
  bus.peer_port = receiver.bound_port();
  hal::socketcan::CanPoseSink::Config sink;
  sink.heartbeat_period_ns = 20'000'000;
  tools::CanOutput out(std::make_unique<hal::socketcan::UdpCanBus>(bus), sink, clock);
  ASSERT_TRUE(out.configure() && out.start());
  auto round = [&](int i) {
    clock.advance_ns(5'000'000);
    ASSERT_TRUE(out.publish(moving_pose(i)));
    ASSERT_TRUE(out.service(0));
    while (receiver.receive(0)) {
    }
  };
  for (int i = 0; i < 10; ++i) round(i);
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) round(i);
  EXPECT_EQ(scope.counted().total(), 0U);
}

}  // namespace
}  // namespace edgepose::test
