// SPDX-License-Identifier: Apache-2.0
/// ModbusTcpClient: a ModbusLink whose bank is a PLC's holding registers, reached over Modbus TCP (libmodbus).
#pragma once

#include <atomic>
#include <mutex>
#include <string>

#include "edgepose/core/time.hpp"
#include "edgepose/hal/modbus/link_counters.hpp"
#include "edgepose/hal/modbus_link.hpp"

typedef struct _modbus modbus_t;  // NOLINT: libmodbus's own opaque type

namespace edgepose::hal::modbus {

/// write_registers() pushes with FC16 and read_registers() fetches with FC03 (split into
/// requests of at most 123 / 125 registers; only each request is atomic on the PLC). A lost
/// link (reset, refused, response timeout, garbled reply) closes the socket; the next call or
/// poll() reconnects, at most once per backoff interval (doubling from reconnect_min_ns to
/// reconnect_max_ns), and fails with disconnected meanwhile. All calls are serialised by one
/// mutex, so the runner and a service thread may share the link.
///
/// Counters: writes/reads = calls that succeeded; peer_requests = requests sent to the PLC;
/// errors = calls that failed; rejected = exception responses from the PLC; reconnects =
/// successful connects after the link was lost (the first connect is not counted).
class ModbusTcpClient final : public ModbusLink {
 public:
  struct Config {
    std::string host = "127.0.0.1";         ///< the PLC's IPv4 address
    std::uint16_t port = 502;
    std::uint8_t unit_id = 1;
    std::uint16_t register_count = 256;     ///< size of our window onto the PLC's registers
    std::uint16_t remote_base_address = 0;  ///< PLC register (0-based, on the wire) of our address 0
    std::int64_t response_timeout_ns = 500'000'000;  ///< per request, and for connect()
    std::int64_t reconnect_min_ns = 100'000'000;
    std::int64_t reconnect_max_ns = 5 * core::kNsPerS;
  };

  explicit ModbusTcpClient(Config config);
  ~ModbusTcpClient() override;

  std::string_view backend() const noexcept override { return "modbus-tcp-client"; }
  ModbusStats stats() const noexcept override { return counters_.snapshot(); }
  bool connected() const noexcept { return connected_.load(); }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  void on_stop() noexcept override;
  core::Status on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept override;
  core::Status on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept override;
  core::Status on_poll(std::int64_t timeout_ns) noexcept override;

  core::Status check_range(std::uint16_t address, std::size_t count, const char* where) noexcept;
  /// With mutex_ held: connects if down and the backoff allows it.
  core::Status ensure_connected(const char* where) noexcept;
  /// With mutex_ held: translates libmodbus's errno after a failed request; drops the link
  /// unless the PLC answered with an exception.
  core::Error request_failed(int err, const char* where) noexcept;
  void drop_link() noexcept;

  Config config_;
  mutable std::mutex mutex_;
  modbus_t* ctx_ = nullptr;
  std::atomic<bool> connected_{false};
  bool ever_connected_ = false;
  std::int64_t next_attempt_ns_ = 0;
  std::int64_t backoff_ns_ = 0;
  LinkCounters counters_;
};

}  // namespace edgepose::hal::modbus
