// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/modbus/modbus_rtu_server.hpp"

#include <modbus/modbus.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

#include "edgepose/core/time.hpp"

namespace edgepose::hal::modbus {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {
constexpr const char* kWhere = "modbus_rtu_server";

timespec to_timespec(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  return {static_cast<time_t>(ns / core::kNsPerS), static_cast<long>(ns % core::kNsPerS)};
}
}  // namespace

ModbusRtuServer::ModbusRtuServer(Config config) : config_(std::move(config)) {}

ModbusRtuServer::~ModbusRtuServer() {
  close_line();
  if (ctx_ != nullptr) modbus_free(ctx_);
}

ModbusRtuServer::Detail ModbusRtuServer::detail() const noexcept {
  return {exceptions_sent_.load(), crc_errors_.load(), truncated_.load(), other_unit_.load()};
}

core::Status ModbusRtuServer::on_configure() {
  close_line();
  if (ctx_ != nullptr) modbus_free(ctx_);
  ctx_ = nullptr;
  if (config_.device.empty()) return fail(make_error(Errc::invalid_config, kWhere, "device is empty: name the serial port"));
  if (config_.unit_id < 1 || config_.unit_id > 247) {
    return fail(make_error(Errc::invalid_config, kWhere, "unit_id %u outside [1, 247]", unsigned{config_.unit_id}));
  }
  if (config_.parity != 'N' && config_.parity != 'E' && config_.parity != 'O') {
    return fail(make_error(Errc::invalid_config, kWhere, "parity '%c': expected N, E or O", config_.parity));
  }
  if (config_.baud <= 0 || config_.data_bits < 5 || config_.data_bits > 8 || config_.stop_bits < 1 || config_.stop_bits > 2) {
    return fail(make_error(Errc::invalid_config, kWhere, "serial settings %d %d%c%d are not valid", config_.baud,
                           config_.data_bits, config_.parity, config_.stop_bits));
  }
  EDGEPOSE_TRY(bank_.configure({config_.register_count, config_.writable_first, config_.writable_count, config_.unit_id}, kWhere));
  // Serial line guide 2.5.1.1: t3.5 = 3.5 characters of 11 bits; fixed 1.75 ms above 19200 baud.
  gap_ns_ = config_.frame_gap_ns > 0 ? config_.frame_gap_ns
            : config_.baud > 19200   ? 1'750'000
                                     : static_cast<std::int64_t>(3.5 * 11.0 * 1e9 / config_.baud);
  // allocation boundary: libmodbus allocates its context here.
  ctx_ = modbus_new_rtu(config_.device.c_str(), config_.baud, config_.parity, config_.data_bits, config_.stop_bits);
  if (ctx_ == nullptr) return fail(make_sys_error(Errc::invalid_config, errno, kWhere, "modbus_new_rtu(%s)", config_.device.c_str()));
  return {};
}

core::Status ModbusRtuServer::on_start() {
  if (modbus_connect(ctx_) != 0) {  // opens the device, sets baud/parity/bits (termios)
    const int err = errno;
    return fail(make_sys_error(err == ENOENT ? Errc::not_found : Errc::io_error, err, kWhere, "open %s: %s",
                               config_.device.c_str(), modbus_strerror(err)));
  }
  fd_ = modbus_get_socket(ctx_);
  used_ = 0;
  discarding_ = false;
  return {};
}

void ModbusRtuServer::on_stop() noexcept { close_line(); }

void ModbusRtuServer::close_line() noexcept {
  if (fd_ >= 0 && ctx_ != nullptr) modbus_close(ctx_);
  fd_ = -1;
}

core::Status ModbusRtuServer::on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept {
  return counters_.count(bank_.write(address, values, "modbus_rtu_server write"), counters_.writes);
}

core::Status ModbusRtuServer::on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept {
  return counters_.count(bank_.read(address, out, "modbus_rtu_server read"), counters_.reads);
}

core::Status ModbusRtuServer::on_poll(std::int64_t timeout_ns) noexcept {
  if (fd_ < 0) return fail(make_error(Errc::invalid_state, kWhere, "serial line not open: start() failed"));
  const std::int64_t deadline = core::monotonic_now_ns() + std::max<std::int64_t>(timeout_ns, 0);
  for (;;) {
    const std::int64_t now = core::monotonic_now_ns();
    std::int64_t wait = deadline - now;
    if (used_ > 0 || discarding_) wait = std::min(wait, last_byte_ns_ + gap_ns_ - now);
    pollfd p{fd_, POLLIN, 0};
    const timespec ts = to_timespec(wait);
    const int ready = ::ppoll(&p, 1, &ts, nullptr);
    if (ready < 0 && errno != EINTR) {
      LinkCounters::bump(counters_.errors);
      return fail(make_sys_error(Errc::io_error, errno, kWhere, "poll %s", config_.device.c_str()));
    }
    if (ready > 0 && (p.revents & (POLLERR | POLLNVAL))) {
      LinkCounters::bump(counters_.errors);
      return fail(make_error(Errc::io_error, kWhere, "%s reports an error", config_.device.c_str()));
    }
    int handled = 0;
    if (ready > 0 && (p.revents & (POLLIN | POLLHUP))) {
      const ssize_t got = ::read(fd_, in_.data() + used_, in_.size() - used_);
      if (got < 0 && errno != EAGAIN && errno != EINTR) {
        const int err = errno;
        LinkCounters::bump(counters_.errors);
        // A pty whose other side closed reads EIO; a USB adapter unplugged reads EIO or ENXIO.
        return fail(make_sys_error(err == EIO || err == ENXIO ? Errc::disconnected : Errc::io_error, err, kWhere,
                                   "read %s", config_.device.c_str()));
      }
      if (got == 0 && (p.revents & POLLHUP)) {
        LinkCounters::bump(counters_.errors);
        return fail(make_error(Errc::disconnected, kWhere, "%s hung up", config_.device.c_str()));
      }
      if (got > 0) {
        last_byte_ns_ = core::monotonic_now_ns();
        if (discarding_) {
          used_ = 0;  // still inside a bad frame: keep dropping until the line is silent
        } else {
          used_ += static_cast<std::size_t>(got);
          handled = take_frames();
        }
      }
    } else if (core::monotonic_now_ns() - last_byte_ns_ >= gap_ns_ && (used_ > 0 || discarding_)) {
      // Silence for t3.5: whatever is buffered is one (short or unknown-function) frame.
      if (!discarding_) {
        handle({in_.data(), used_});
        handled = 1;
      }
      used_ = 0;
      discarding_ = false;
    }
    if (handled > 0 || core::monotonic_now_ns() >= deadline) return {};
  }
}

int ModbusRtuServer::take_frames() noexcept {
  int handled = 0;
  while (used_ >= 2 && !discarding_) {
    const std::size_t need = rtu_request_bytes({in_.data(), used_});
    if (need == 0 || need > kMaxRtuAduBytes) {
      if (used_ >= kMaxRtuAduBytes) {  // longer than any ADU: garbage
        ++truncated_;
        LinkCounters::bump(counters_.rejected);
        used_ = 0;
        discarding_ = true;
      }
      break;
    }
    if (used_ < need) break;
    handle({in_.data(), need});
    ++handled;
    if (discarding_) {
      used_ = 0;
      break;
    }
    std::memmove(in_.data(), in_.data() + need, used_ - need);
    used_ -= need;
  }
  return handled;
}

void ModbusRtuServer::handle(std::span<const std::uint8_t> frame) noexcept {
  const Decision d = check_rtu_adu(frame, bank_.layout());
  std::size_t pdu_bytes = 0;
  std::span<std::uint8_t> pdu{out_.data() + 1, kMaxPduBytes};
  switch (d.verdict) {
    case Verdict::drop:
      LinkCounters::bump(counters_.rejected);
      if (d.drop == DropReason::bad_crc) {
        ++crc_errors_;
        discarding_ = true;  // the frame boundary is unknown now: resync at the next gap
      } else if (d.drop == DropReason::wrong_unit) {
        ++other_unit_;
      } else {
        ++truncated_;
      }
      return;
    case Verdict::exception:
      pdu_bytes = exception_pdu(d.function, d.exception, pdu);
      LinkCounters::bump(counters_.rejected);
      ++exceptions_sent_;
      break;
    case Verdict::serve:
      pdu_bytes = bank_.serve(d.request, pdu);
      LinkCounters::bump(counters_.peer_requests);
      break;
    case Verdict::incomplete: return;
  }
  out_[0] = d.unit_id;
  const std::size_t body = 1 + pdu_bytes;
  const std::uint16_t crc = crc16({out_.data(), body});
  out_[body] = static_cast<std::uint8_t>(crc & 0xFF);
  out_[body + 1] = static_cast<std::uint8_t>(crc >> 8);
  const ssize_t sent = ::write(fd_, out_.data(), body + 2);
  if (sent != static_cast<ssize_t>(body + 2)) LinkCounters::bump(counters_.errors);
}

}  // namespace edgepose::hal::modbus
