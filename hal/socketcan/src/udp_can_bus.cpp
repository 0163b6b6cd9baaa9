// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/socketcan/udp_can_bus.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

#include "edgepose/core/time.hpp"

namespace edgepose::hal::socketcan {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {

/// Waits until `fd` is ready for `events` or `deadline_ns` passes. Returns 1 ready, 0 deadline, -1 errno.
int wait_until(int fd, short events, std::int64_t deadline_ns) noexcept {
  const std::int64_t wait_ns = deadline_ns - core::monotonic_now_ns();
  if (wait_ns <= 0) return 0;
  const timespec wait{static_cast<time_t>(wait_ns / core::kNsPerS), static_cast<long>(wait_ns % core::kNsPerS)};
  pollfd p{fd, events, 0};
  const int n = ::ppoll(&p, 1, &wait, nullptr);
  if (n < 0) return errno == EINTR ? 1 : -1;  // EINTR: just try again
  return n;
}

}  // namespace

void pack_udp_can(const CanFrame& frame, std::array<std::uint8_t, kUdpCanDatagramBytes>& out) noexcept {
  std::uint32_t word = frame.id & kCanIdMask;
  if (frame.extended) word |= kCanIdExtended;
  if (frame.remote) word |= kCanIdRemote;
  out = {};
  for (int i = 0; i < 4; ++i) out[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(word >> (24 - 8 * i));
  out[4] = frame.dlc;
  for (std::size_t i = 0; i < frame.dlc && i < 8; ++i) out[8 + i] = frame.data[i];
}

UdpCanBus::~UdpCanBus() { close_socket(); }

void UdpCanBus::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

core::Status UdpCanBus::on_configure() {
  close_socket();
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(config_.bind_port);
  if (::inet_pton(AF_INET, config_.bind_address.c_str(), &local.sin_addr) != 1) {
    return fail(make_error(Errc::invalid_config, "udp_can", "bind_address '%s' is not an IPv4 address", config_.bind_address.c_str()));
  }
  peer_ = {};
  peer_.sin_family = AF_INET;
  peer_.sin_port = htons(config_.peer_port);
  if (config_.peer_port != 0 && ::inet_pton(AF_INET, config_.peer_address.c_str(), &peer_.sin_addr) != 1) {
    return fail(make_error(Errc::invalid_config, "udp_can", "peer_address '%s' is not an IPv4 address", config_.peer_address.c_str()));
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return fail(make_sys_error(Errc::io_error, errno, "udp_can", "socket()"));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int err = errno;
    close_socket();
    return fail(make_sys_error(Errc::io_error, err, "udp_can", "bind %s:%u", config_.bind_address.c_str(), unsigned{config_.bind_port}));
  }
  socklen_t length = sizeof local;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length) != 0) {
    const int err = errno;
    close_socket();
    return fail(make_sys_error(Errc::io_error, err, "udp_can", "getsockname"));
  }
  bound_port_ = ntohs(local.sin_port);
  return {};
}

core::Status UdpCanBus::on_send(const CanFrame& frame, std::int64_t timeout_ns) noexcept {
  if (config_.peer_port == 0) {
    ++stats_.tx_errors;
    return fail(make_error(Errc::disconnected, "udp_can", "no peer_port configured: this bus only receives"));
  }
  std::array<std::uint8_t, kUdpCanDatagramBytes> datagram;
  pack_udp_can(frame, datagram);
  const std::int64_t deadline = core::monotonic_now_ns() + timeout_ns;
  for (;;) {
    const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                               reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    if (n == static_cast<ssize_t>(datagram.size())) {
      ++stats_.tx;
      return {};
    }
    const int err = n < 0 ? errno : EMSGSIZE;
    if (err == EINTR) continue;
    if (err != EAGAIN && err != EWOULDBLOCK && err != ENOBUFS) {
      ++stats_.tx_errors;
      return fail(make_sys_error(Errc::io_error, err, "udp_can", "sendto %s:%u", config_.peer_address.c_str(), unsigned{config_.peer_port}));
    }
    const int ready = wait_until(fd_, POLLOUT, deadline);
    if (ready == 0) {
      ++stats_.timeouts;
      ++stats_.tx_errors;
      return fail(make_error(Errc::timeout, "udp_can", "socket buffer full for %lld ns", static_cast<long long>(timeout_ns)));
    }
    if (ready < 0) {
      ++stats_.tx_errors;
      return fail(make_sys_error(Errc::io_error, errno, "udp_can", "poll for send"));
    }
  }
}

core::Result<CanFrame> UdpCanBus::on_receive(std::int64_t timeout_ns) noexcept {
  const std::int64_t deadline = core::monotonic_now_ns() + timeout_ns;
  // One byte more than a datagram: a longer one shows up as the wrong size.
  std::array<std::uint8_t, kUdpCanDatagramBytes + 1> buffer;
  for (;;) {
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      if (err != EAGAIN && err != EWOULDBLOCK) {
        return fail(make_sys_error(Errc::io_error, err, "udp_can", "recv on port %u", unsigned{bound_port_}));
      }
      const int ready = wait_until(fd_, POLLIN, deadline);
      if (ready == 0) {
        ++stats_.timeouts;
        return fail(make_error(Errc::timeout, "udp_can", "no frame within %lld ns", static_cast<long long>(timeout_ns)));
      }
      if (ready < 0) return fail(make_sys_error(Errc::io_error, errno, "udp_can", "poll for receive"));
      continue;
    }
    const std::int64_t now = core::monotonic_now_ns();
    if (n != static_cast<ssize_t>(kUdpCanDatagramBytes)) {
      ++stats_.rx_corrupt;
      return fail(make_error(Errc::corrupt_data, "udp_can", "datagram of %zd bytes, expected %zu", n, kUdpCanDatagramBytes));
    }
    const std::uint32_t word = (std::uint32_t{buffer[0]} << 24) | (std::uint32_t{buffer[1]} << 16) |
                               (std::uint32_t{buffer[2]} << 8) | std::uint32_t{buffer[3]};
    CanFrame frame;
    frame.id = word & kCanIdMask;
    frame.extended = (word & kCanIdExtended) != 0;
    frame.remote = (word & kCanIdRemote) != 0;
    frame.dlc = buffer[4];
    if (frame.dlc > 8 || buffer[5] != 0 || buffer[6] != 0 || buffer[7] != 0 ||
        (!frame.extended && (word & kCanIdError) == 0 && frame.id > 0x7FFU)) {
      ++stats_.rx_corrupt;
      return fail(make_error(Errc::corrupt_data, "udp_can", "bad datagram: id word 0x%08X dlc %u reserved %02X%02X%02X", word,
                             unsigned{frame.dlc}, buffer[5], buffer[6], buffer[7]));
    }
    for (std::size_t i = 0; i < 8; ++i) frame.data[i] = i < frame.dlc ? buffer[8 + i] : 0;
    if ((word & kCanIdError) != 0) {
      if (count_error_frame(frame.id, frame.data, stats_, errors_) > 0) {
        return fail(make_error(Errc::disconnected, "udp_can", "bus off (error frame 0x%X from the peer)", frame.id));
      }
      if (now >= deadline) {  // a flood of error frames still ends at the deadline
        ++stats_.timeouts;
        return fail(make_error(Errc::timeout, "udp_can", "only error frames within %lld ns", static_cast<long long>(timeout_ns)));
      }
      continue;  // counted, not delivered
    }
    frame.t_host_ns = now;
    ++stats_.rx;
    return frame;
  }
}

}  // namespace edgepose::hal::socketcan
