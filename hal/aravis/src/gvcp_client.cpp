// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/aravis/gvcp_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>

#include "edgepose/core/time.hpp"

namespace edgepose::hal::aravis {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {
constexpr std::uint8_t kKey = 0x42;             // every GVCP command starts with it
constexpr std::uint8_t kFlagAckRequired = 0x01;
constexpr std::uint16_t kReadRegCmd = 0x0080;
constexpr std::uint16_t kReadRegAck = 0x0081;

void put16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v & 0xFFU);
}
void put32(std::uint8_t* p, std::uint32_t v) noexcept {
  put16(p, static_cast<std::uint16_t>(v >> 16));
  put16(p + 2, static_cast<std::uint16_t>(v & 0xFFFFU));
}
std::uint16_t get16(const std::uint8_t* p) noexcept { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }
std::uint32_t get32(const std::uint8_t* p) noexcept {
  return (std::uint32_t{get16(p)} << 16) | get16(p + 2);
}
}  // namespace

GvcpClient::~GvcpClient() { close(); }

void GvcpClient::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

core::Status GvcpClient::open(const std::string& ipv4, std::uint16_t port) {
  close();
  sockaddr_in peer{};
  peer.sin_family = AF_INET;
  peer.sin_port = htons(port);
  if (::inet_pton(AF_INET, ipv4.c_str(), &peer.sin_addr) != 1) {
    return fail(make_error(Errc::invalid_config, "gvcp", "camera address '%s' is not an IPv4 address", ipv4.c_str()));
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return fail(make_sys_error(Errc::io_error, errno, "gvcp", "socket()"));
  // A connected UDP socket reports ICMP "port unreachable" as ECONNREFUSED and lets the kernel
  // pick the source address, which is the interface Aravis must listen on.
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) != 0) {
    const int err = errno;
    close();
    return fail(make_sys_error(Errc::io_error, err, "gvcp", "connect %s:%u", ipv4.c_str(), unsigned{port}));
  }
  sockaddr_in local{};
  socklen_t length = sizeof local;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length) != 0 ||
      ::inet_ntop(AF_INET, &local.sin_addr, local_address_, sizeof local_address_) == nullptr) {
    const int err = errno;
    close();
    return fail(make_sys_error(Errc::io_error, err, "gvcp", "getsockname for %s", ipv4.c_str()));
  }
  return {};
}

core::Result<std::uint32_t> GvcpClient::read_register(std::uint32_t address, int timeout_ms) noexcept {
  if (fd_ < 0) return fail(make_error(Errc::invalid_state, "gvcp", "read_register before open"));
  const std::uint16_t request_id = next_request_id_;
  next_request_id_ = static_cast<std::uint16_t>(next_request_id_ == 0xFFFF ? 1 : next_request_id_ + 1);  // 0 is not valid

  std::array<std::uint8_t, 12> command{};
  command[0] = kKey;
  command[1] = kFlagAckRequired;
  put16(&command[2], kReadRegCmd);
  put16(&command[4], 4);  // payload: one address
  put16(&command[6], request_id);
  put32(&command[8], address);
  if (::send(fd_, command.data(), command.size(), MSG_NOSIGNAL) < 0) {
    if (errno == ECONNREFUSED) return fail(make_error(Errc::disconnected, "gvcp", "camera port unreachable"));
    return fail(make_sys_error(Errc::io_error, errno, "gvcp", "send READREG"));
  }

  const std::int64_t deadline = core::monotonic_now_ns() + std::int64_t{timeout_ms} * core::kNsPerMs;
  std::array<std::uint8_t, 64> ack{};
  for (;;) {
    const std::int64_t left_ms = (deadline - core::monotonic_now_ns()) / core::kNsPerMs;
    if (left_ms < 0) break;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left_ms));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    const ssize_t n = ::recv(fd_, ack.data(), ack.size(), 0);
    if (n < 0) {
      if (errno == ECONNREFUSED) return fail(make_error(Errc::disconnected, "gvcp", "camera port unreachable"));
      if (errno == EINTR) continue;
      return fail(make_sys_error(Errc::io_error, errno, "gvcp", "recv READREG_ACK"));
    }
    if (n < 8) return fail(make_error(Errc::corrupt_data, "gvcp", "%zd-byte GVCP answer", n));
    if (get16(&ack[6]) != request_id) continue;  // a late answer to an earlier request
    if (get16(&ack[2]) != kReadRegAck) {
      return fail(make_error(Errc::corrupt_data, "gvcp", "answer 0x%04x is not READREG_ACK", unsigned{get16(&ack[2])}));
    }
    const std::uint16_t status = get16(&ack[0]);
    if (status != 0) {
      auto e = make_error(Errc::io_error, "gvcp", "READREG 0x%08x: GVCP status 0x%04x", address, unsigned{status});
      e.sys_errno = status;
      return fail(e);
    }
    if (n < 12) return fail(make_error(Errc::corrupt_data, "gvcp", "READREG_ACK without a value"));
    return get32(&ack[8]);
  }
  return fail(make_error(Errc::timeout, "gvcp", "no READREG_ACK within %d ms", timeout_ms));
}

}  // namespace edgepose::hal::aravis
