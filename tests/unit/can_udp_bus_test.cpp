// SPDX-License-Identifier: Apache-2.0
// UdpCanBus: the 16-byte datagram layout (golden bytes by hand from docs/can.md), malformed
// datagrams from a raw UDP socket, error frames from a simulated controller, failure codes.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "edgepose/hal/socketcan/udp_can_bus.hpp"

namespace edgepose::hal::socketcan {
namespace {

using core::Errc;
using Datagram = std::array<std::uint8_t, kUdpCanDatagramBytes>;

// By hand: id 0x123 big-endian 00 00 01 23, dlc 4, three zero bytes, DE AD BE EF, zero padding.
TEST(UdpCanDatagram, GoldenStandardFrame) {
  Datagram d;
  pack_udp_can({0x123, false, false, 4, {0xDE, 0xAD, 0xBE, 0xEF, 0x55, 0x55, 0, 0}, 0}, d);
  EXPECT_EQ(d, (Datagram{0x00, 0x00, 0x01, 0x23, 4, 0, 0, 0, 0xDE, 0xAD, 0xBE, 0xEF, 0, 0, 0, 0}));
}

// By hand: 0x18FF0001 | extended flag 0x80000000 = 0x98FF0001 -> 98 FF 00 01; RTR adds 0x40000000.
TEST(UdpCanDatagram, GoldenExtendedAndRemoteFrames) {
  Datagram d;
  pack_udp_can({0x18FF0001, true, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}, 0}, d);
  EXPECT_EQ(d, (Datagram{0x98, 0xFF, 0x00, 0x01, 8, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8}));
  pack_udp_can({0x7FF, false, true, 0, {}, 0}, d);
  EXPECT_EQ(d, (Datagram{0x40, 0x00, 0x07, 0xFF, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

/// A plain UDP socket that sends raw bytes to a port on loopback.
class RawSender {
 public:
  RawSender() : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {}
  ~RawSender() { ::close(fd_); }
  void send(std::uint16_t port, const void* bytes, std::size_t size) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::sendto(fd_, bytes, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to), static_cast<ssize_t>(size));
  }

 private:
  int fd_;
};

TEST(UdpCanBus, MalformedDatagramsAreCountedAndReportedThenGoodOnesStillArrive) {
  UdpCanBus bus({});
  ASSERT_TRUE(bus.configure() && bus.start());
  RawSender raw;
  const Datagram good{0x00, 0x00, 0x01, 0x23, 2, 0, 0, 0, 0xAA, 0xBB, 0, 0, 0, 0, 0, 0};
  Datagram bad_dlc = good;
  bad_dlc[4] = 9;
  Datagram bad_reserved = good;
  bad_reserved[6] = 1;
  Datagram bad_id = good;
  bad_id[2] = 0x08;  // 0x823 on an 11-bit frame
  raw.send(bus.bound_port(), good.data(), 15);  // short
  const std::array<std::uint8_t, 17> long_one{};
  raw.send(bus.bound_port(), long_one.data(), long_one.size());
  raw.send(bus.bound_port(), bad_dlc.data(), bad_dlc.size());
  raw.send(bus.bound_port(), bad_reserved.data(), bad_reserved.size());
  raw.send(bus.bound_port(), bad_id.data(), bad_id.size());
  raw.send(bus.bound_port(), good.data(), good.size());
  for (int i = 0; i < 5; ++i) {
    auto r = bus.receive(1'000'000'000);
    ASSERT_FALSE(r) << "datagram " << i << " should be rejected";
    EXPECT_EQ(r.error().code, Errc::corrupt_data) << r.error().message();
  }
  auto ok = bus.receive(1'000'000'000);
  ASSERT_TRUE(ok) << ok.error().message();
  EXPECT_EQ(ok->id, 0x123U);
  EXPECT_EQ(ok->dlc, 2);
  EXPECT_EQ(ok->data[1], 0xBB);
  EXPECT_EQ(bus.stats().rx_corrupt, 5U);
  EXPECT_EQ(bus.stats().rx, 1U);
}

// Error frames as SocketCAN writes them (linux/can/error.h): id 0x20000004 = error flag +
// controller class, byte 1 = 0x10 (rx error-passive); id 0x20000040 = bus-off.
TEST(UdpCanBus, ErrorFramesAreCountedAndBusOffReportsDisconnected) {
  UdpCanBus bus({});
  ASSERT_TRUE(bus.configure() && bus.start());
  RawSender raw;
  const Datagram passive{0x20, 0x00, 0x00, 0x04, 8, 0, 0, 0, 0x00, 0x10, 0, 0, 0, 0, 0, 0};
  const Datagram bus_off{0x20, 0x00, 0x00, 0x40, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  raw.send(bus.bound_port(), passive.data(), passive.size());
  raw.send(bus.bound_port(), bus_off.data(), bus_off.size());
  auto r = bus.receive(1'000'000'000);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::disconnected) << r.error().message();
  EXPECT_EQ(bus.stats().error_frames, 2U);
  EXPECT_EQ(bus.stats().bus_off, 1U);
  EXPECT_EQ(bus.error_counters().error_passive, 1U);
  EXPECT_EQ(bus.stats().rx, 0U);
}

TEST(UdpCanBus, ReceiveOnlyBusRefusesToSendAndBadAddressesFailConfigure) {
  UdpCanBus bus({});
  ASSERT_TRUE(bus.configure() && bus.start());
  EXPECT_EQ(bus.send({0x100, false, false, 0, {}, 0}, 0).error().code, Errc::disconnected);
  EXPECT_EQ(bus.stats().tx_errors, 1U);
  UdpCanBus bad({"not-an-address", 0, "127.0.0.1", 1});
  auto r = bad.configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_config);
  EXPECT_NE(r.error().message().find("not-an-address"), std::string_view::npos);
}

TEST(UdpCanBus, ABusyPortFailsConfigureWithIoError) {
  UdpCanBus first({});
  ASSERT_TRUE(first.configure());
  UdpCanBus second({"127.0.0.1", first.bound_port(), "127.0.0.1", 0});
  auto r = second.configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::io_error);
  EXPECT_NE(r.error().sys_errno, 0);
}

}  // namespace
}  // namespace edgepose::hal::socketcan
