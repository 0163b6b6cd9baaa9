// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/socketcan/socket_can_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "edgepose/core/time.hpp"

namespace edgepose::hal::socketcan {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {

static_assert(kCanIdExtended == CAN_EFF_FLAG && kCanIdRemote == CAN_RTR_FLAG && kCanIdError == CAN_ERR_FLAG);

/// Errno values that mean the interface or the controller is gone.
bool is_link_down(int err) noexcept { return err == ENETDOWN || err == ENXIO || err == ENODEV || err == ENETUNREACH; }

int wait_until(int fd, short events, std::int64_t deadline_ns, std::int64_t max_wait_ns) noexcept {
  std::int64_t wait_ns = deadline_ns - core::monotonic_now_ns();
  if (wait_ns <= 0) return 0;
  if (max_wait_ns > 0 && wait_ns > max_wait_ns) wait_ns = max_wait_ns;
  const timespec wait{static_cast<time_t>(wait_ns / core::kNsPerS), static_cast<long>(wait_ns % core::kNsPerS)};
  pollfd p{fd, events, 0};
  const int n = ::ppoll(&p, 1, &wait, nullptr);
  if (n < 0) return errno == EINTR ? 1 : -1;
  return 1;  // ready or a slice passed: the caller retries and checks the deadline itself
}

}  // namespace

SocketCanBus::~SocketCanBus() { close_socket(); }

void SocketCanBus::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

core::Status SocketCanBus::on_configure() {
  if (config_.interface.empty() || config_.interface.size() >= IFNAMSIZ) {
    return fail(make_error(Errc::invalid_config, "socketcan", "interface '%s': expected 1..%d characters (can0, vcan0)",
                           config_.interface.c_str(), IFNAMSIZ - 1));
  }
  return {};
}

core::Status SocketCanBus::on_start() {
  close_socket();
  bus_off_ = false;
  const char* ifname = config_.interface.c_str();
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      return fail(make_sys_error(Errc::unsupported, err, "socketcan", "this kernel has no CAN_RAW sockets (modprobe can-raw; see docs/can.md)"));
    }
    return fail(make_sys_error(Errc::io_error, err, "socketcan", "socket(PF_CAN)"));
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) {
    const int err = errno;
    close_socket();
    return fail(make_sys_error(err == ENODEV ? Errc::not_found : Errc::io_error, err, "socketcan",
                               "no CAN interface '%s' (ip link add dev %s type vcan, or check the board file)", ifname, ifname));
  }
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0) {
    close_socket();
    return fail(make_error(Errc::disconnected, "socketcan", "interface %s is down (ip link set %s up)", ifname, ifname));
  }
  const can_err_mask_t err_mask = config_.error_classes & CAN_ERR_MASK;
  const int own = config_.receive_own_frames ? 1 : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0 ||
      ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) != 0) {
    const int err = errno;
    close_socket();
    return fail(make_sys_error(Errc::io_error, err, "socketcan", "setsockopt on %s", ifname));
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int err = errno;
    close_socket();
    return fail(make_sys_error(is_link_down(err) ? Errc::disconnected : Errc::io_error, err, "socketcan", "bind to %s", ifname));
  }
  if (starts_++ > 0) ++reconnects_;
  return {};
}

void SocketCanBus::on_stop() noexcept { close_socket(); }

bool SocketCanBus::link_up() const noexcept {
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, config_.interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) != 0) return false;  // gone altogether
  return (ifr.ifr_flags & IFF_UP) != 0;
}

core::Status SocketCanBus::on_send(const CanFrame& frame, std::int64_t timeout_ns) noexcept {
  if (bus_off_) {
    ++stats_.tx_errors;
    return fail(make_error(Errc::disconnected, "socketcan", "%s is bus-off: waiting for the controller restart (restart-ms)",
                           config_.interface.c_str()));
  }
  can_frame out{};
  out.can_id = (frame.id & CAN_EFF_MASK) | (frame.extended ? CAN_EFF_FLAG : 0U) | (frame.remote ? CAN_RTR_FLAG : 0U);
  out.len = frame.dlc;
  std::memcpy(out.data, frame.data.data(), frame.dlc);
  const std::int64_t deadline = core::monotonic_now_ns() + timeout_ns;
  for (;;) {
    const ssize_t n = ::send(fd_, &out, sizeof out, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof out)) {
      ++stats_.tx;
      return {};
    }
    const int err = n < 0 ? errno : EIO;
    if (err == EINTR) continue;
    if (is_link_down(err)) {
      ++stats_.tx_errors;
      return fail(make_sys_error(Errc::disconnected, err, "socketcan", "send on %s", config_.interface.c_str()));
    }
    if (err != EAGAIN && err != EWOULDBLOCK && err != ENOBUFS) {
      ++stats_.tx_errors;
      return fail(make_sys_error(Errc::io_error, err, "socketcan", "send on %s", config_.interface.c_str()));
    }
    // Queue full. CAN_RAW reports ENOBUFS when the device queue is full and poll() may not wake
    // for it, so wait in 1 ms slices.
    if (core::monotonic_now_ns() >= deadline) {
      ++stats_.timeouts;
      ++stats_.tx_errors;
      return fail(make_error(Errc::timeout, "socketcan", "tx queue of %s full for %lld ns", config_.interface.c_str(),
                             static_cast<long long>(timeout_ns)));
    }
    if (wait_until(fd_, POLLOUT, deadline, core::kNsPerMs) < 0) {
      ++stats_.tx_errors;
      return fail(make_sys_error(Errc::io_error, errno, "socketcan", "poll for send on %s", config_.interface.c_str()));
    }
  }
}

core::Result<CanFrame> SocketCanBus::on_receive(std::int64_t timeout_ns) noexcept {
  const std::int64_t deadline = core::monotonic_now_ns() + timeout_ns;
  for (;;) {
    can_frame in{};
    const ssize_t n = ::recv(fd_, &in, sizeof in, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      if (is_link_down(err)) {
        return fail(make_sys_error(Errc::disconnected, err, "socketcan", "receive on %s", config_.interface.c_str()));
      }
      if (err != EAGAIN && err != EWOULDBLOCK) {
        return fail(make_sys_error(Errc::io_error, err, "socketcan", "receive on %s", config_.interface.c_str()));
      }
      if (core::monotonic_now_ns() >= deadline) {
        // The kernel reports an interface going down once per socket (sk_err), and a send may
        // already have taken that report: ask the interface itself before calling it a timeout.
        if (!link_up()) {
          return fail(make_error(Errc::disconnected, "socketcan", "interface %s is down", config_.interface.c_str()));
        }
        ++stats_.timeouts;
        return fail(make_error(Errc::timeout, "socketcan", "no frame on %s within %lld ns", config_.interface.c_str(),
                               static_cast<long long>(timeout_ns)));
      }
      if (wait_until(fd_, POLLIN, deadline, 0) < 0) {
        return fail(make_sys_error(Errc::io_error, errno, "socketcan", "poll for receive on %s", config_.interface.c_str()));
      }
      continue;
    }
    const std::int64_t now = core::monotonic_now_ns();
    if (n != static_cast<ssize_t>(sizeof in) || in.len > 8) {  // CAN FD frames cannot arrive: FD is not enabled
      ++stats_.rx_corrupt;
      return fail(make_error(Errc::corrupt_data, "socketcan", "read %zd bytes, dlc %u on %s", n, unsigned{in.len}, config_.interface.c_str()));
    }
    CanFrame frame;
    frame.dlc = in.len;
    std::memcpy(frame.data.data(), in.data, in.len);
    if ((in.can_id & CAN_ERR_FLAG) != 0) {
      const int change = count_error_frame(in.can_id & CAN_ERR_MASK, frame.data, stats_, errors_);
      if (change > 0) {
        bus_off_ = true;
        return fail(make_error(Errc::disconnected, "socketcan", "%s went bus-off", config_.interface.c_str()));
      }
      if (change < 0) bus_off_ = false;
      if (now >= deadline) {
        ++stats_.timeouts;
        return fail(make_error(Errc::timeout, "socketcan", "only error frames on %s within %lld ns", config_.interface.c_str(),
                               static_cast<long long>(timeout_ns)));
      }
      continue;  // counted, not delivered
    }
    bus_off_ = false;  // a data frame arrived: the controller is back on the bus
    frame.extended = (in.can_id & CAN_EFF_FLAG) != 0;
    frame.remote = (in.can_id & CAN_RTR_FLAG) != 0;
    frame.id = in.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.t_host_ns = now;
    ++stats_.rx;
    return frame;
  }
}

}  // namespace edgepose::hal::socketcan
