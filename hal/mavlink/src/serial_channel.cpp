// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mavlink/serial_channel.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

#include "edgepose/core/time.hpp"

namespace edgepose::hal::mavlink {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {

// The termios speed constant of a baud rate, or B0 when there is none.
speed_t speed_of(std::uint32_t baud) noexcept {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    case 4000000: return B4000000;
    default: return B0;
  }
}

timespec to_timespec(std::int64_t ns) noexcept {
  return {static_cast<time_t>(ns / core::kNsPerS), static_cast<long>(ns % core::kNsPerS)};
}

}  // namespace

core::Status SerialChannel::open() {
  close();
  const speed_t speed = speed_of(config_.baud);
  if (speed == B0) {
    return fail(make_error(Errc::invalid_config, "mavlink_serial", "baud %u is not a termios rate (57600, 115200, 921600, ...)", config_.baud));
  }
  if (config_.write_timeout_ns <= 0) return fail(make_error(Errc::invalid_config, "mavlink_serial", "write_timeout must be > 0"));
  fd_ = ::open(config_.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    return fail(make_sys_error(err == ENOENT ? Errc::not_found : Errc::io_error, err, "mavlink_serial", "open %s", config_.device.c_str()));
  }
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const int err = errno;
    close();
    return fail(make_sys_error(Errc::io_error, err, "mavlink_serial", "%s is not a terminal (tcgetattr)", config_.device.c_str()));
  }
  ::cfmakeraw(&tio);                       // no echo, no line editing, no CR/LF mapping, 8 bits
  tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CRTSCTS);  // no parity, 1 stop bit, no flow control
  tio.c_cflag |= CLOCAL | CREAD;           // ignore modem lines, enable the receiver
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 || ::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const int err = errno;
    close();
    return fail(make_sys_error(Errc::io_error, err, "mavlink_serial", "configure %s at %u baud", config_.device.c_str(), config_.baud));
  }
  return {};
}

core::Status SerialChannel::write(std::span<const std::uint8_t> bytes) noexcept {
  if (fd_ < 0) return fail(make_error(Errc::invalid_state, "mavlink_serial", "channel not open"));
  const std::int64_t deadline = core::monotonic_now_ns() + config_.write_timeout_ns;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    const int err = errno;
    if (n < 0 && err == EINTR) continue;
    if (n < 0 && err != EAGAIN && err != EWOULDBLOCK) {
      const Errc code = (err == EIO || err == ENXIO || err == ENODEV) ? Errc::disconnected : Errc::io_error;
      return fail(make_sys_error(code, err, "mavlink_serial", "write %s", config_.device.c_str()));
    }
    const std::int64_t left = deadline - core::monotonic_now_ns();
    if (left <= 0) {
      return fail(make_error(Errc::timeout, "mavlink_serial", "%s: wrote %zu of %zu bytes in the write timeout", config_.device.c_str(), done, bytes.size()));
    }
    const timespec wait = to_timespec(left);
    pollfd p{fd_, POLLOUT, 0};
    if (::ppoll(&p, 1, &wait, nullptr) < 0 && errno != EINTR) return fail(make_sys_error(Errc::io_error, errno, "mavlink_serial", "poll"));
    if ((p.revents & (POLLERR | POLLHUP)) != 0) {
      return fail(make_error(Errc::disconnected, "mavlink_serial", "%s hung up", config_.device.c_str()));
    }
  }
  return {};
}

core::Result<std::size_t> SerialChannel::read(std::span<std::uint8_t> out, std::int64_t timeout_ns) noexcept {
  if (fd_ < 0) return fail(make_error(Errc::invalid_state, "mavlink_serial", "channel not open"));
  const std::int64_t deadline = core::monotonic_now_ns() + timeout_ns;
  for (;;) {
    const ssize_t n = ::read(fd_, out.data(), out.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      return fail(make_sys_error(Errc::io_error, errno, "mavlink_serial", "read %s", config_.device.c_str()));
    }
    const std::int64_t left = deadline - core::monotonic_now_ns();
    if (left <= 0) return std::size_t{0};
    const timespec wait = to_timespec(left);
    pollfd p{fd_, POLLIN, 0};
    if (::ppoll(&p, 1, &wait, nullptr) < 0 && errno != EINTR) return fail(make_sys_error(Errc::io_error, errno, "mavlink_serial", "poll"));
    if ((p.revents & POLLIN) == 0 && (p.revents & (POLLERR | POLLHUP)) != 0) {
      return fail(make_error(Errc::io_error, "mavlink_serial", "%s hung up", config_.device.c_str()));
    }
  }
}

void SerialChannel::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace edgepose::hal::mavlink
