// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mavlink/udp_channel.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

#include "edgepose/core/time.hpp"

namespace edgepose::hal::mavlink {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

core::Status UdpChannel::open() {
  close();
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(config_.bind_port.value_or(0));
  if (::inet_pton(AF_INET, config_.bind_address.c_str(), &local.sin_addr) != 1) {
    return fail(make_error(Errc::invalid_config, "mavlink_udp", "bind_address '%s' is not an IPv4 address", config_.bind_address.c_str()));
  }
  sockaddr_in peer{};
  peer.sin_family = AF_INET;
  peer.sin_port = htons(config_.peer_port);
  if (::inet_pton(AF_INET, config_.peer_address.c_str(), &peer.sin_addr) != 1) {
    return fail(make_error(Errc::invalid_config, "mavlink_udp", "peer address '%s' is not an IPv4 address", config_.peer_address.c_str()));
  }
  if (config_.peer_port == 0) return fail(make_error(Errc::invalid_config, "mavlink_udp", "peer port 0: give the receiver's port (14550)"));
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return fail(make_sys_error(Errc::io_error, errno, "mavlink_udp", "socket()"));
  const int one = 1;
  (void)::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int err = errno;
    close();
    return fail(make_sys_error(Errc::io_error, err, "mavlink_udp", "bind %s:%u", config_.bind_address.c_str(), unsigned{config_.bind_port.value_or(0)}));
  }
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) != 0) {
    const int err = errno;
    close();
    return fail(make_sys_error(Errc::io_error, err, "mavlink_udp", "connect %s:%u", config_.peer_address.c_str(), unsigned{config_.peer_port}));
  }
  socklen_t length = sizeof local;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length) != 0) {
    const int err = errno;
    close();
    return fail(make_sys_error(Errc::io_error, err, "mavlink_udp", "getsockname"));
  }
  bound_port_ = ntohs(local.sin_port);
  return {};
}

core::Status UdpChannel::write(std::span<const std::uint8_t> bytes) noexcept {
  if (fd_ < 0) return fail(make_error(Errc::invalid_state, "mavlink_udp", "channel not open"));
  for (;;) {
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n == static_cast<ssize_t>(bytes.size())) return {};
    if (n >= 0) return fail(make_error(Errc::io_error, "mavlink_udp", "sent %zd of %zu bytes", n, bytes.size()));
    const int err = errno;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
      return fail(make_sys_error(Errc::timeout, err, "mavlink_udp", "socket buffer full"));
    }
    if (err == ECONNREFUSED || err == EHOSTUNREACH || err == ENETUNREACH) {
      return fail(make_sys_error(Errc::disconnected, err, "mavlink_udp", "peer %s:%u unreachable", config_.peer_address.c_str(), unsigned{config_.peer_port}));
    }
    return fail(make_sys_error(Errc::io_error, err, "mavlink_udp", "send to %s:%u", config_.peer_address.c_str(), unsigned{config_.peer_port}));
  }
}

core::Result<std::size_t> UdpChannel::read(std::span<std::uint8_t> out, std::int64_t timeout_ns) noexcept {
  if (fd_ < 0) return fail(make_error(Errc::invalid_state, "mavlink_udp", "channel not open"));
  const std::int64_t deadline = core::monotonic_now_ns() + timeout_ns;
  for (;;) {
    const ssize_t n = ::recv(fd_, out.data(), out.size(), MSG_DONTWAIT);
    if (n >= 0) return static_cast<std::size_t>(n);
    const int err = errno;
    // ECONNREFUSED here reports an earlier send to a closed port; the send side counts it.
    if (err != EAGAIN && err != EWOULDBLOCK && err != EINTR && err != ECONNREFUSED) {
      return fail(make_sys_error(Errc::io_error, err, "mavlink_udp", "recv"));
    }
    const std::int64_t left = deadline - core::monotonic_now_ns();
    if (left <= 0) return std::size_t{0};
    const timespec wait{static_cast<time_t>(left / core::kNsPerS), static_cast<long>(left % core::kNsPerS)};
    pollfd p{fd_, POLLIN, 0};
    if (::ppoll(&p, 1, &wait, nullptr) < 0 && errno != EINTR) return fail(make_sys_error(Errc::io_error, errno, "mavlink_udp", "poll"));
  }
}

void UdpChannel::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace edgepose::hal::mavlink
