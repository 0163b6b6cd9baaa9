// SPDX-License-Identifier: Apache-2.0
// ModbusTcpServer over real loopback sockets: each failure class of ROBOT_CELL.md sent by a raw
// client, checking the exception response (bytes written out by hand from the Modbus
// Application Protocol V1.1b3, sections 4.4.1 and 7) or the silence / close, and that the
// server keeps serving afterwards. Also: several clients, the client limit, idle timeout, and
// a peer never seeing half of one write_registers() call.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <memory>

#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#include "modbus_test_peer.hpp"

namespace edgepose::test::modbus {
namespace {

using hal::modbus::ModbusTcpServer;

ModbusTcpServer::Config cell_config() {
  ModbusTcpServer::Config c;
  c.port = 0;
  c.register_count = 64;
  c.writable_first = 10;  // the command / handshake block
  c.writable_count = 4;
  c.max_clients = 3;
  return c;
}

class ModbusTcpServerWire : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<ModbusTcpServer>(cell_config());
    ASSERT_TRUE(server_->configure());
    ASSERT_TRUE(server_->start());
    const std::array<std::uint16_t, 3> pose{0x1111, 0x2222, 0x3333};
    ASSERT_TRUE(server_->write_registers(0, pose));
    service_ = std::make_unique<ServiceThread>(*server_);
  }
  void TearDown() override {
    service_.reset();
    EXPECT_TRUE(server_->stop());
  }
  // A fresh connection still reads registers 0..2.
  void expect_still_serving() {
    RawClient c(server_->bound_port());
    ASSERT_TRUE(c.connected());
    c.send(tcp_adu(0x0077, {0x03, 0x00, 0x00, 0x00, 0x03}));
    EXPECT_EQ(c.receive(15), tcp_reply(0x0077, {0x03, 0x06, 0x11, 0x11, 0x22, 0x22, 0x33, 0x33}));
  }
  // Sends one ADU and expects the exception response with this function and code.
  void expect_exception(const Bytes& pdu, std::uint8_t function, std::uint8_t code) {
    RawClient c(server_->bound_port());
    c.send(tcp_adu(0x0042, pdu));
    EXPECT_EQ(c.receive(9), tcp_reply(0x0042, {static_cast<std::uint8_t>(function | 0x80), code}))
        << "function " << int{function};
    // the same connection stays usable
    c.send(tcp_adu(0x0043, {0x03, 0x00, 0x01, 0x00, 0x01}));
    EXPECT_EQ(c.receive(11), tcp_reply(0x0043, {0x03, 0x02, 0x22, 0x22}));
  }

  std::unique_ptr<ModbusTcpServer> server_;
  std::unique_ptr<ServiceThread> service_;
};

TEST_F(ModbusTcpServerWire, ServesReadsAndWritableWrites) {
  RawClient c(server_->bound_port());
  c.send(tcp_adu(1, {0x06, 0x00, 10, 0xAB, 0xCD}));
  EXPECT_EQ(c.receive(12), tcp_reply(1, {0x06, 0x00, 10, 0xAB, 0xCD}));
  std::array<std::uint16_t, 1> cmd{};
  ASSERT_TRUE(server_->read_registers(10, cmd));
  EXPECT_EQ(cmd[0], 0xABCD);
  expect_still_serving();
  EXPECT_GE(server_->stats().peer_requests, 2U);
}

TEST_F(ModbusTcpServerWire, QuantityZeroAndAboveLimitsAreIllegalValue) {
  expect_exception({0x03, 0x00, 0x00, 0x00, 0x00}, 0x03, 0x03);
  expect_exception({0x03, 0x00, 0x00, 0x00, 126}, 0x03, 0x03);
  expect_exception({0x10, 0x00, 10, 0x00, 0x00, 0x00}, 0x10, 0x03);
}

TEST_F(ModbusTcpServerWire, AddressPlusQuantityPastTheMapIsIllegalAddress) {
  expect_exception({0x03, 0x00, 60, 0x00, 10}, 0x03, 0x02);
  expect_exception({0x03, 0xFF, 0xFF, 0x00, 0x02}, 0x03, 0x02);
}

TEST_F(ModbusTcpServerWire, WritingAReadOnlyRegisterIsIllegalAddressAndChangesNothing) {
  expect_exception({0x06, 0x00, 0x00, 0x00, 0x00}, 0x06, 0x02);
  expect_exception({0x10, 0x00, 13, 0x00, 0x02, 0x04, 0, 1, 0, 2}, 0x10, 0x02);  // 13 ok, 14 read-only
  std::array<std::uint16_t, 1> r{};
  ASSERT_TRUE(server_->read_registers(0, r));
  EXPECT_EQ(r[0], 0x1111);
}

TEST_F(ModbusTcpServerWire, UnknownFunctionAndBareFunctionCode) {
  expect_exception({0x2B, 0x0E, 0x01, 0x00}, 0x2B, 0x01);
  expect_exception({0x03}, 0x03, 0x03);
}

TEST_F(ModbusTcpServerWire, WrongUnitIdGetsSilenceAndTheConnectionStays) {
  RawClient c(server_->bound_port());
  c.send(tcp_adu(5, {0x03, 0x00, 0x00, 0x00, 0x01}, 9));
  EXPECT_TRUE(c.silent());
  c.send(tcp_adu(6, {0x03, 0x00, 0x00, 0x00, 0x01}));
  EXPECT_EQ(c.receive(11), tcp_reply(6, {0x03, 0x02, 0x11, 0x11}));
  EXPECT_GE(server_->detail().frames_dropped, 1U);
}

TEST_F(ModbusTcpServerWire, LengthLargerThanSentWaitsAndTheRestCompletesIt) {
  RawClient c(server_->bound_port());
  Bytes adu = tcp_adu(7, {0x03, 0x00, 0x00, 0x00, 0x01});
  adu[5] = 8;  // claims two more PDU bytes than sent
  c.send(adu);
  EXPECT_TRUE(c.silent());
  expect_still_serving();  // other clients are not held up
  c.send({0x00, 0x00});    // now the PDU is 7 bytes: a read with trailing bytes -> illegal value
  EXPECT_EQ(c.receive(9), tcp_reply(7, {0x83, 0x03}));
}

TEST_F(ModbusTcpServerWire, LengthSmallerThanSentDesynchronisesAndIsClosed) {
  RawClient c(server_->bound_port());
  Bytes adu = tcp_adu(8, {0x03, 0x00, 0x00, 0x00, 0x01});
  adu[5] = 4;  // PDU of 3 bytes; the last 2 bytes become the start of a "next" header
  c.send(adu);
  EXPECT_EQ(c.receive(9), tcp_reply(8, {0x83, 0x03}));
  // The leftover 2 bytes plus a proper request make a header with protocol id != 0.
  c.send(tcp_adu(9, {0x03, 0x00, 0x00, 0x00, 0x01}));
  EXPECT_TRUE(c.closed_by_server());
  expect_still_serving();
}

TEST_F(ModbusTcpServerWire, BadProtocolIdClosesTheConnection) {
  RawClient c(server_->bound_port());
  Bytes adu = tcp_adu(10, {0x03, 0x00, 0x00, 0x00, 0x01});
  adu[2] = 0x12;
  c.send(adu);
  EXPECT_TRUE(c.closed_by_server());
  EXPECT_GE(server_->detail().clients_framing_closed, 1U);
  expect_still_serving();
}

TEST_F(ModbusTcpServerWire, PipelinedRequestsInOneSegmentAreAnsweredInOrder) {
  RawClient c(server_->bound_port());
  Bytes segment = tcp_adu(20, {0x03, 0x00, 0x00, 0x00, 0x01});
  const Bytes second = tcp_adu(21, {0x03, 0x00, 0x02, 0x00, 0x01});
  const Bytes third = tcp_adu(22, {0x41});
  segment.insert(segment.end(), second.begin(), second.end());
  segment.insert(segment.end(), third.begin(), third.end());
  c.send(segment);
  Bytes expected = tcp_reply(20, {0x03, 0x02, 0x11, 0x11});
  const Bytes r2 = tcp_reply(21, {0x03, 0x02, 0x33, 0x33});
  const Bytes r3 = tcp_reply(22, {0xC1, 0x01});
  expected.insert(expected.end(), r2.begin(), r2.end());
  expected.insert(expected.end(), r3.begin(), r3.end());
  EXPECT_EQ(c.receive(expected.size()), expected);
}

TEST_F(ModbusTcpServerWire, ARequestSplitAcrossSegmentsIsAnsweredOnceWhole) {
  RawClient c(server_->bound_port());
  const Bytes adu = tcp_adu(30, {0x03, 0x00, 0x01, 0x00, 0x02});
  for (std::size_t i = 0; i < adu.size(); ++i) {
    c.send({adu[i]});
    if (i + 1 < adu.size()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(c.receive(13), tcp_reply(30, {0x03, 0x04, 0x22, 0x22, 0x33, 0x33}));
}

TEST_F(ModbusTcpServerWire, SeveralClientsAtOnceAndTheLimitIsEnforced) {
  RawClient a(server_->bound_port()), b(server_->bound_port()), c(server_->bound_port());
  for (RawClient* x : {&a, &b, &c}) {
    x->send(tcp_adu(40, {0x03, 0x00, 0x00, 0x00, 0x01}));
    EXPECT_EQ(x->receive(11), tcp_reply(40, {0x03, 0x02, 0x11, 0x11}));
  }
  RawClient d(server_->bound_port());  // max_clients = 3
  EXPECT_TRUE(d.closed_by_server());
  EXPECT_EQ(server_->detail().clients_refused, 1U);
  EXPECT_EQ(server_->stats().reconnects, 3U);  // accepted connections
}

TEST(ModbusTcpServer, IdleClientsAreClosed) {
  auto config = cell_config();
  config.idle_timeout_ns = 100'000'000;
  ModbusTcpServer server(config);
  ASSERT_TRUE(server.configure() && server.start());
  ServiceThread service(server);
  RawClient c(server.bound_port());
  EXPECT_TRUE(c.closed_by_server(2000));
  EXPECT_EQ(server.detail().clients_idle_closed, 1U);
}

TEST(ModbusTcpServer, ConfigErrorsAreClear) {
  auto bad_address = cell_config();
  bad_address.bind_address = "localhost";
  EXPECT_EQ(ModbusTcpServer(bad_address).configure().error().code, core::Errc::invalid_config);
  auto bad_range = cell_config();
  bad_range.writable_first = 62;
  EXPECT_EQ(ModbusTcpServer(bad_range).configure().error().code, core::Errc::invalid_config);
  auto taken = cell_config();
  ModbusTcpServer first(taken);
  ASSERT_TRUE(first.configure() && first.start());
  taken.port = first.bound_port();
  ModbusTcpServer second(taken);
  ASSERT_TRUE(second.configure());
  const auto s = second.start();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, core::Errc::io_error);
  EXPECT_EQ(s.error().sys_errno, EADDRINUSE);
}

TEST(ModbusTcpServer, APeerNeverSeesHalfAPose) {
  // The estimator writes 40 registers, all the same value, as fast as it can; a peer reading
  // them over TCP must always see 40 equal values.
  ModbusTcpServer server(cell_config());
  ASSERT_TRUE(server.configure() && server.start());
  ServiceThread service(server);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    std::array<std::uint16_t, 40> v{};
    for (std::uint16_t i = 0; !stop; ++i) {
      v.fill(i);
      (void)server.write_registers(20, v);
    }
  });
  RawClient c(server.bound_port());
  int torn = 0;
  for (std::uint16_t n = 0; n < 300; ++n) {
    c.send(tcp_adu(n, {0x03, 0x00, 20, 0x00, 40}));
    const auto r = c.receive(9 + 80);
    ASSERT_TRUE(r);
    for (std::size_t i = 1; i < 40; ++i) {
      if ((*r)[9 + 2 * i] != (*r)[9] || (*r)[10 + 2 * i] != (*r)[10]) ++torn;
    }
  }
  stop = true;
  writer.join();
  EXPECT_EQ(torn, 0);
}

}  // namespace
}  // namespace edgepose::test::modbus
