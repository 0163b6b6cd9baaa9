// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/modbus/modbus_tcp_client.hpp"

#include <arpa/inet.h>
#include <modbus/modbus.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <ctime>

#include "edgepose/hal/modbus/modbus_request.hpp"

namespace edgepose::hal::modbus {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {
constexpr const char* kWhere = "modbus_tcp_client";

bool is_plc_exception(int err) noexcept { return err > MODBUS_ENOBASE && err <= EMBXGTAR; }
}  // namespace

ModbusTcpClient::ModbusTcpClient(Config config) : config_(std::move(config)) {}

ModbusTcpClient::~ModbusTcpClient() {
  if (ctx_ != nullptr) {
    modbus_close(ctx_);
    modbus_free(ctx_);
  }
}

core::Status ModbusTcpClient::on_configure() {
  const std::lock_guard lock(mutex_);
  if (ctx_ != nullptr) {
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
  }
  in_addr probe{};
  if (::inet_pton(AF_INET, config_.host.c_str(), &probe) != 1) {
    return fail(make_error(Errc::invalid_config, kWhere, "host '%s' is not an IPv4 address", config_.host.c_str()));
  }
  if (config_.register_count == 0 ||
      std::uint32_t{config_.remote_base_address} + config_.register_count > 65536U) {
    return fail(make_error(Errc::invalid_config, kWhere, "registers %u+%u do not fit the PLC's 16-bit address space",
                           unsigned{config_.remote_base_address}, unsigned{config_.register_count}));
  }
  if (config_.response_timeout_ns <= 0 || config_.reconnect_min_ns <= 0 ||
      config_.reconnect_max_ns < config_.reconnect_min_ns) {
    return fail(make_error(Errc::invalid_config, kWhere, "timeouts must be > 0 and reconnect_max_ns >= reconnect_min_ns"));
  }
  // allocation boundary: libmodbus allocates its context (and nothing per request).
  ctx_ = modbus_new_tcp(config_.host.c_str(), config_.port);
  if (ctx_ == nullptr) return fail(make_sys_error(Errc::invalid_config, errno, kWhere, "modbus_new_tcp"));
  const auto us = config_.response_timeout_ns / 1000;
  (void)modbus_set_response_timeout(ctx_, static_cast<std::uint32_t>(us / 1'000'000), static_cast<std::uint32_t>(us % 1'000'000));
  (void)modbus_set_slave(ctx_, config_.unit_id);
  return {};
}

core::Status ModbusTcpClient::on_start() {
  const std::lock_guard lock(mutex_);
  backoff_ns_ = config_.reconnect_min_ns;
  next_attempt_ns_ = 0;
  ever_connected_ = false;
  // A PLC that is not up yet is not a start() failure: calls fail with disconnected and the
  // link comes up on a later call.
  (void)ensure_connected(kWhere);
  return {};
}

void ModbusTcpClient::on_stop() noexcept {
  const std::lock_guard lock(mutex_);
  drop_link();
}

void ModbusTcpClient::drop_link() noexcept {
  if (ctx_ != nullptr) modbus_close(ctx_);
  connected_ = false;
}

core::Status ModbusTcpClient::ensure_connected(const char* where) noexcept {
  if (connected_) return {};
  const std::int64_t now = core::monotonic_now_ns();
  if (now < next_attempt_ns_) {
    return fail(make_error(Errc::disconnected, where, "PLC %s:%u unreachable; next attempt in %lld ms", config_.host.c_str(),
                           unsigned{config_.port}, static_cast<long long>((next_attempt_ns_ - now) / 1'000'000)));
  }
  if (modbus_connect(ctx_) != 0) {  // bounded by the response timeout (non-blocking connect)
    const int err = errno;
    modbus_close(ctx_);
    next_attempt_ns_ = now + backoff_ns_;
    backoff_ns_ = std::min(2 * backoff_ns_, config_.reconnect_max_ns);
    return fail(make_sys_error(Errc::disconnected, err, where, "connect to PLC %s:%u", config_.host.c_str(),
                               unsigned{config_.port}));
  }
  connected_ = true;
  backoff_ns_ = config_.reconnect_min_ns;
  if (ever_connected_) LinkCounters::bump(counters_.reconnects);
  ever_connected_ = true;
  return {};
}

core::Error ModbusTcpClient::request_failed(int err, const char* where) noexcept {
  LinkCounters::bump(counters_.errors);
  if (is_plc_exception(err)) {  // the PLC answered: the link is fine
    LinkCounters::bump(counters_.rejected);
    core::Error e = make_error(Errc::io_error, where, "PLC exception %d: %s", err - MODBUS_ENOBASE, modbus_strerror(err));
    e.sys_errno = err;
    return e;
  }
  // Reset, timeout, or a reply that does not match: a late or stray reply would confuse the
  // next request, so start over on a fresh connection (at once on the next call).
  drop_link();
  next_attempt_ns_ = 0;
  // modbus_strerror() knows both errno and libmodbus's own codes (EMBBADDATA ...).
  core::Error e = make_error(Errc::disconnected, where, "PLC %s:%u: %s", config_.host.c_str(), unsigned{config_.port},
                             modbus_strerror(err));
  e.sys_errno = err;
  return e;
}

core::Status ModbusTcpClient::check_range(std::uint16_t address, std::size_t count, const char* where) noexcept {
  if (count == 0 || std::size_t{address} + count > config_.register_count) {
    LinkCounters::bump(counters_.errors);
    return fail(make_error(Errc::invalid_argument, where, "registers %u+%zu outside the window of %u", unsigned{address},
                           count, unsigned{config_.register_count}));
  }
  return {};
}

core::Status ModbusTcpClient::on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept {
  constexpr const char* where = "modbus_tcp_client write";
  EDGEPOSE_TRY(check_range(address, values.size(), where));
  const std::lock_guard lock(mutex_);
  if (auto s = ensure_connected(where); !s) {
    LinkCounters::bump(counters_.errors);
    return s;
  }
  for (std::size_t done = 0; done < values.size();) {
    const std::size_t n = std::min<std::size_t>(kMaxWriteQuantity, values.size() - done);
    LinkCounters::bump(counters_.peer_requests);
    if (modbus_write_registers(ctx_, config_.remote_base_address + address + static_cast<int>(done), static_cast<int>(n),
                               values.data() + done) != static_cast<int>(n)) {
      return fail(request_failed(errno, where));
    }
    done += n;
  }
  LinkCounters::bump(counters_.writes);
  return {};
}

core::Status ModbusTcpClient::on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept {
  constexpr const char* where = "modbus_tcp_client read";
  EDGEPOSE_TRY(check_range(address, out.size(), where));
  const std::lock_guard lock(mutex_);
  if (auto s = ensure_connected(where); !s) {
    LinkCounters::bump(counters_.errors);
    return s;
  }
  for (std::size_t done = 0; done < out.size();) {
    const std::size_t n = std::min<std::size_t>(kMaxReadQuantity, out.size() - done);
    LinkCounters::bump(counters_.peer_requests);
    if (modbus_read_registers(ctx_, config_.remote_base_address + address + static_cast<int>(done), static_cast<int>(n),
                              out.data() + done) != static_cast<int>(n)) {
      return fail(request_failed(errno, where));
    }
    done += n;
  }
  LinkCounters::bump(counters_.reads);
  return {};
}

core::Status ModbusTcpClient::on_poll(std::int64_t timeout_ns) noexcept {
  constexpr const char* where = "modbus_tcp_client poll";
  int fd = -1;
  core::Status link;
  std::int64_t backoff_wait = 0;
  {
    const std::lock_guard lock(mutex_);
    link = ensure_connected(where);
    if (link) {
      fd = modbus_get_socket(ctx_);
    } else {
      backoff_wait = std::clamp<std::int64_t>(next_attempt_ns_ - core::monotonic_now_ns(), 0, std::max<std::int64_t>(timeout_ns, 0));
    }
  }
  if (!link) {
    // Wait (without the lock) until the next attempt is due or the timeout ends, then report.
    const timespec ts{static_cast<time_t>(backoff_wait / core::kNsPerS), static_cast<long>(backoff_wait % core::kNsPerS)};
    (void)::nanosleep(&ts, nullptr);
    return link;
  }
  // Wait without the lock so that register calls go ahead; wake early if the PLC closes.
  const std::int64_t wait = std::max<std::int64_t>(timeout_ns, 0);
  const timespec ts{static_cast<time_t>(wait / core::kNsPerS), static_cast<long>(wait % core::kNsPerS)};
  pollfd p{fd, POLLIN | POLLRDHUP, 0};
  if (::ppoll(&p, 1, &ts, nullptr) <= 0) return {};
  const std::lock_guard lock(mutex_);
  if (!connected_ || modbus_get_socket(ctx_) != fd) return {};  // the other thread moved on
  std::uint8_t byte = 0;
  const ssize_t got = ::recv(fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
  if (got == 0 || (got < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
    const int err = got == 0 ? ECONNRESET : errno;
    LinkCounters::bump(counters_.errors);
    drop_link();
    next_attempt_ns_ = 0;
    return fail(make_sys_error(Errc::disconnected, err, where, "PLC %s:%u closed the connection", config_.host.c_str(),
                               unsigned{config_.port}));
  }
  if (got > 0) (void)modbus_flush(ctx_);  // bytes nobody asked for: discard them
  return {};
}

}  // namespace edgepose::hal::modbus
