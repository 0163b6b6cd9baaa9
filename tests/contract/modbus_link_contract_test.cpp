// SPDX-License-Identifier: Apache-2.0
// ModbusLink contract. Only the mock exists in the foundation (no file format fits a live
// register bank); the libmodbus TCP/RTU backends of the robot-cell issue join this suite.
#include <gtest/gtest.h>

#include <array>
#include <functional>

#include "edgepose/hal/mock/mock_modbus_link.hpp"

namespace edgepose::contract {
namespace {

using core::Errc;
using hal::ModbusLink;

struct LinkCase {
  std::string name;
  std::function<std::unique_ptr<ModbusLink>()> make;
  friend void PrintTo(const LinkCase& c, std::ostream* os) { *os << c.name; }
};

class ModbusLinkContract : public ::testing::TestWithParam<LinkCase> {};

TEST_P(ModbusLinkContract, CallsNeedStart) {
  auto link = GetParam().make();
  std::array<std::uint16_t, 2> regs{1, 2};
  EXPECT_EQ(link->write_registers(0, regs).error().code, Errc::invalid_state);
  EXPECT_EQ(link->poll(0).error().code, Errc::invalid_state);
}

TEST_P(ModbusLinkContract, WhatIsWrittenReadsBack) {
  auto link = GetParam().make();
  ASSERT_TRUE(link->configure() && link->start());
  const std::array<std::uint16_t, 4> out{0x1234, 0xABCD, 0, 0xFFFF};
  ASSERT_TRUE(link->write_registers(10, out));
  std::array<std::uint16_t, 4> in{};
  ASSERT_TRUE(link->read_registers(10, in));
  EXPECT_EQ(in, out);
  EXPECT_TRUE(link->poll(0));
}

TEST_P(ModbusLinkContract, RangesOutsideTheBankAreRefused) {
  auto link = GetParam().make();
  ASSERT_TRUE(link->configure() && link->start());
  std::array<std::uint16_t, 4> regs{};
  EXPECT_EQ(link->write_registers(254, regs).error().code, Errc::invalid_argument);
  EXPECT_EQ(link->read_registers(65535, regs).error().code, Errc::invalid_argument);
  EXPECT_EQ(link->write_registers(0, std::span<const std::uint16_t>{}).error().code, Errc::invalid_argument);
  EXPECT_GE(link->stats().errors, 3U);
}

INSTANTIATE_TEST_SUITE_P(Backends, ModbusLinkContract,
                         ::testing::Values(LinkCase{"mock", [] {
                           return std::make_unique<hal::mock::MockModbusLink>(hal::mock::MockModbusLink::Config{256});
                         }}),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(MockModbusLink, ThePeerSeesOurWritesAndWeSeeThePeers) {
  hal::mock::MockModbusLink link({64});
  ASSERT_TRUE(link.configure() && link.start());
  const std::array<std::uint16_t, 2> pose{7, 8};
  ASSERT_TRUE(link.write_registers(4, pose));
  std::array<std::uint16_t, 2> seen{};
  ASSERT_TRUE(link.peer_read(4, seen));
  EXPECT_EQ(seen, pose);
  const std::array<std::uint16_t, 1> trigger{1};
  ASSERT_TRUE(link.peer_write(0, trigger));
  std::array<std::uint16_t, 1> cmd{};
  ASSERT_TRUE(link.read_registers(0, cmd));
  EXPECT_EQ(cmd[0], 1);
}

TEST(MockModbusLink, ALostLinkFailsCallsAndCountsTheReconnect) {
  hal::mock::MockModbusLink link({64});
  ASSERT_TRUE(link.configure() && link.start());
  link.set_link_down(true);
  const std::array<std::uint16_t, 1> v{1};
  EXPECT_EQ(link.write_registers(0, v).error().code, Errc::disconnected);
  EXPECT_EQ(link.poll(0).error().code, Errc::disconnected);
  link.set_link_down(false);
  EXPECT_TRUE(link.write_registers(0, v));
  EXPECT_EQ(link.stats().reconnects, 1U);
}

}  // namespace
}  // namespace edgepose::contract
