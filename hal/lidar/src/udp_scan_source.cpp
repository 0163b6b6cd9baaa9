// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/udp_scan_source.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace edgepose::hal::lidar {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {
constexpr std::size_t kMaxBatch = 1024;
}

UdpScanSource::UdpScanSource(Config config) : PacketScanSource(config), config_(std::move(config)) {}

UdpScanSource::~UdpScanSource() { close_socket(); }

void UdpScanSource::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

core::Status UdpScanSource::configure_transport(const PacketDecoder& decoder) {
  close_socket();
  received_ = next_ = 0;
  if (config_.batch == 0 || config_.batch > kMaxBatch) {
    return fail(make_error(Errc::invalid_config, "udp", "batch %zu outside [1, %zu]", config_.batch, kMaxBatch));
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(config_.port.value_or(decoder.default_port()));
  if (::inet_pton(AF_INET, config_.bind_address.c_str(), &address.sin_addr) != 1) {
    return fail(make_error(Errc::invalid_config, "udp", "bind_address '%s' is not an IPv4 address", config_.bind_address.c_str()));
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return fail(make_sys_error(Errc::io_error, errno, "udp", "socket()"));
  const int one = 1;
  (void)::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (config_.receive_buffer_bytes > 0) {
    // Best effort: the kernel caps it at net.core.rmem_max.
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &config_.receive_buffer_bytes, sizeof config_.receive_buffer_bytes);
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int err = errno;
    close_socket();
    return fail(make_sys_error(Errc::io_error, err, "udp", "bind %s:%u", config_.bind_address.c_str(), unsigned{ntohs(address.sin_port)}));
  }
  socklen_t length = sizeof address;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    return fail(make_sys_error(Errc::io_error, errno, "udp", "getsockname"));
  }
  bound_port_ = ntohs(address.sin_port);

  // One byte more than a packet: a longer datagram shows up as the wrong size, not a valid one.
  slot_bytes_ = decoder.packet_bytes() + 1;
  slots_ = std::make_unique<std::byte[]>(slot_bytes_ * config_.batch);
  messages_ = std::make_unique<mmsghdr[]>(config_.batch);
  iovecs_ = std::make_unique<iovec[]>(config_.batch);
  for (std::size_t i = 0; i < config_.batch; ++i) {
    iovecs_[i] = {slots_.get() + i * slot_bytes_, slot_bytes_};
    std::memset(&messages_[i], 0, sizeof(mmsghdr));
    messages_[i].msg_hdr.msg_iov = &iovecs_[i];
    messages_[i].msg_hdr.msg_iovlen = 1;
  }
  return {};
}

core::Status UdpScanSource::start_transport() {
  if (fd_ < 0) return fail(make_error(Errc::invalid_state, "udp", "socket not open: configure() failed"));
  return {};
}

core::Result<PacketScanSource::Read> UdpScanSource::next_packet(std::int64_t deadline_ns) noexcept {
  for (;;) {
    if (next_ < received_) {
      const std::size_t i = next_++;
      return Read{ReadKind::packet, {slots_.get() + i * slot_bytes_, messages_[i].msg_len}};
    }
    const int n = ::recvmmsg(fd_, messages_.get(), static_cast<unsigned>(config_.batch), MSG_DONTWAIT, nullptr);
    if (n > 0) {
      received_ = static_cast<std::size_t>(n);
      next_ = 0;
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      return fail(make_sys_error(Errc::io_error, errno, "udp", "recvmmsg on port %u", unsigned{bound_port_}));
    }
    const std::int64_t now = core::monotonic_now_ns();
    if (now >= deadline_ns) return Read{ReadKind::timeout, {}};
    const std::int64_t wait_ns = deadline_ns - now;
    const timespec wait{static_cast<time_t>(wait_ns / core::kNsPerS), static_cast<long>(wait_ns % core::kNsPerS)};
    pollfd p{fd_, POLLIN, 0};
    if (::ppoll(&p, 1, &wait, nullptr) < 0 && errno != EINTR) {
      return fail(make_sys_error(Errc::io_error, errno, "udp", "poll on port %u", unsigned{bound_port_}));
    }
  }
}

}  // namespace edgepose::hal::lidar
