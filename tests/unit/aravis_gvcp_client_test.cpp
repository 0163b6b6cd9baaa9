// SPDX-License-Identifier: Apache-2.0
// GvcpClient against a hand-written UDP peer on 127.0.0.1: the bytes of READREG_CMD and the
// answers are laid out by hand from the GigE Vision GVCP headers (command: 0x42, flags,
// command 0x0080, length, req_id, addresses; acknowledge: status, 0x0081, length, ack_id,
// values; all big-endian).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <thread>
#include <vector>

#include "edgepose/hal/aravis/gvcp_client.hpp"

namespace edgepose::hal::aravis {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// A UDP socket on 127.0.0.1 that answers each request with what `reply` makes of it.
class Peer {
 public:
  Peer() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t n = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~Peer() { ::close(fd_); }
  std::uint16_t port() const { return port_; }

  /// Waits for one request (<= 1 s), stores it, sends `answer(request)` unless empty.
  template <typename F>
  void serve_one(F answer) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) return;
    std::array<std::uint8_t, 64> buf{};
    sockaddr_in from{};
    socklen_t n = sizeof from;
    const ssize_t got = ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &n);
    request.assign(buf.begin(), buf.begin() + (got > 0 ? got : 0));
    const Bytes out = answer(request);
    if (!out.empty()) ::sendto(fd_, out.data(), out.size(), 0, reinterpret_cast<sockaddr*>(&from), n);
  }
  Bytes request;

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

Bytes ack(std::uint16_t status, std::uint16_t code, std::uint8_t id_hi, std::uint8_t id_lo, const Bytes& value) {
  Bytes b(8 + value.size());
  b[0] = static_cast<std::uint8_t>(status >> 8);
  b[1] = static_cast<std::uint8_t>(status & 0xFF);
  b[2] = static_cast<std::uint8_t>(code >> 8);
  b[3] = static_cast<std::uint8_t>(code & 0xFF);
  b[5] = static_cast<std::uint8_t>(value.size());
  b[6] = id_hi;
  b[7] = id_lo;
  for (std::size_t i = 0; i < value.size(); ++i) b[8 + i] = value[i];
  return b;
}

TEST(AravisGvcpClient, SendsAReadRegCommandAndDecodesTheAck) {
  Peer peer;
  GvcpClient client;
  ASSERT_TRUE(client.open("127.0.0.1", peer.port()));
  EXPECT_STREQ(client.local_address(), "127.0.0.1");
  std::thread t([&] {
    peer.serve_one([](const Bytes& r) { return ack(0, 0x0081, r[6], r[7], {0x00, 0x01, 0x00, 0x02}); });
  });
  auto v = client.read_register(0x0934, 500);
  t.join();
  ASSERT_TRUE(v) << v.error().message();
  EXPECT_EQ(*v, 0x00010002U);
  // 0x42, ack required, READREG_CMD, 4 payload bytes, req_id 1, address 0x00000934.
  EXPECT_EQ(peer.request, (Bytes{0x42, 0x01, 0x00, 0x80, 0x00, 0x04, 0x00, 0x01, 0x00, 0x00, 0x09, 0x34}));
}

TEST(AravisGvcpClient, ANonZeroStatusIsAnIoErrorKeepingTheStatus) {
  Peer peer;
  GvcpClient client;
  ASSERT_TRUE(client.open("127.0.0.1", peer.port()));
  std::thread t([&] { peer.serve_one([](const Bytes& r) { return ack(0x8006, 0x0081, r[6], r[7], {}); }); });
  auto v = client.read_register(0x0000, 500);
  t.join();
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().code, core::Errc::io_error);
  EXPECT_EQ(v.error().sys_errno, 0x8006) << "GEV_STATUS_ACCESS_DENIED kept";
}

TEST(AravisGvcpClient, AWrongAnswerIsCorruptAndSilenceATimeout) {
  Peer peer;
  GvcpClient client;
  ASSERT_TRUE(client.open("127.0.0.1", peer.port()));
  std::thread t([&] { peer.serve_one([](const Bytes& r) { return ack(0, 0x0083, r[6], r[7], {0, 0, 0, 0}); }); });
  auto wrong = client.read_register(0x0000, 500);  // 0x0083 is WRITEREG_ACK
  t.join();
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().code, core::Errc::corrupt_data);

  std::thread s([&] { peer.serve_one([](const Bytes&) { return Bytes{}; }); });
  auto silent = client.read_register(0x0000, 100);
  s.join();
  ASSERT_FALSE(silent);
  EXPECT_EQ(silent.error().code, core::Errc::timeout);
}

TEST(AravisGvcpClient, NobodyListeningIsDisconnectedAtOnce) {
  std::uint16_t port = 0;
  {
    Peer gone;  // bound, then closed: nothing listens on that port now
    port = gone.port();
  }
  GvcpClient client;
  ASSERT_TRUE(client.open("127.0.0.1", port));
  auto v = client.read_register(0x0000, 1000);
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().code, core::Errc::disconnected) << "ICMP port unreachable on loopback";
}

TEST(AravisGvcpClient, BadAddressesAreConfigErrors) {
  GvcpClient client;
  EXPECT_EQ(client.open("camera.local").error().code, core::Errc::invalid_config);
  EXPECT_EQ(client.read_register(0, 10).error().code, core::Errc::invalid_state);
}

}  // namespace
}  // namespace edgepose::hal::aravis
