// SPDX-License-Identifier: Apache-2.0
/// ModbusTcpServer: a ModbusLink whose bank peers (PLCs, mbpoll) read and write over Modbus TCP.
#pragma once

#include <poll.h>

#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "edgepose/core/time.hpp"
#include "edgepose/hal/modbus/link_counters.hpp"
#include "edgepose/hal/modbus/register_bank.hpp"
#include "edgepose/hal/modbus_link.hpp"

namespace edgepose::hal::modbus {

/// Serves several clients from poll() (no threads of its own). Every request goes through
/// check_tcp_adu() and is answered by this class from the RegisterBank: peer bytes never
/// reach libmodbus. The estimator may call write_registers()/read_registers() from another
/// thread while one service thread calls poll().
///
/// Counters (stats()): peer_requests = requests answered with a normal response; rejected =
/// requests answered with an exception plus frames dropped (wrong unit id, broken MBAP);
/// errors = failed read/write_registers() calls and socket errors (reset, send failure);
/// reconnects = client connections accepted. detail() splits these further.
class ModbusTcpServer final : public ModbusLink {
 public:
  struct Config {
    std::string bind_address = "127.0.0.1";  ///< IPv4 address to listen on ("0.0.0.0": every interface)
    std::uint16_t port = 502;                 ///< 0: an ephemeral port, see bound_port()
    std::uint8_t unit_id = 1;                 ///< requests for another unit id are dropped
    bool accept_unit_ff = true;               ///< also serve unit 0xFF (TCP guide 4.4.1; libmodbus's default)
    std::uint16_t register_count = 256;       ///< bank size; addresses are 0-based
    std::uint16_t writable_first = 0;         ///< peers may write [first, first + count) only
    std::uint16_t writable_count = 0;         ///< 0: peers may write nothing
    std::size_t max_clients = 4;              ///< more simultaneous connections are refused (closed)
    std::int64_t idle_timeout_ns = 60 * core::kNsPerS;  ///< close a client silent this long; 0: never
  };

  /// Finer counters than ModbusStats (all since configure()).
  struct Detail {
    std::uint64_t exceptions_sent = 0;
    std::uint64_t frames_dropped = 0;       ///< wrong unit, bad MBAP protocol id or length
    std::uint64_t clients_refused = 0;      ///< connections closed at once: max_clients reached
    std::uint64_t clients_idle_closed = 0;  ///< closed after idle_timeout_ns
    std::uint64_t clients_framing_closed = 0;  ///< closed because the MBAP header was broken
  };

  explicit ModbusTcpServer(Config config);
  ~ModbusTcpServer() override;

  std::string_view backend() const noexcept override { return "modbus-tcp-server"; }
  ModbusStats stats() const noexcept override { return counters_.snapshot(); }
  Detail detail() const noexcept;
  /// The port actually listened on (after start()); differs from Config::port when that is 0.
  std::uint16_t bound_port() const noexcept { return bound_port_.load(); }
  /// Clients connected now.
  std::size_t client_count() const noexcept { return clients_open_.load(); }

 private:
  struct Client {
    int fd = -1;
    std::size_t used = 0;
    std::int64_t last_activity_ns = 0;
    std::array<std::uint8_t, 2 * kMaxTcpAduBytes> in{};
  };

  core::Status on_configure() override;
  core::Status on_start() override;
  void on_stop() noexcept override;
  core::Status on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept override;
  core::Status on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept override;
  core::Status on_poll(std::int64_t timeout_ns) noexcept override;

  void accept_clients() noexcept;
  void service(Client& client) noexcept;
  bool answer(Client& client, const Decision& d) noexcept;
  void close_client(Client& client) noexcept;
  void close_all() noexcept;

  Config config_;
  RegisterBank bank_;
  int listen_fd_ = -1;
  std::atomic<std::uint16_t> bound_port_{0};
  std::atomic<std::size_t> clients_open_{0};
  std::vector<Client> clients_;
  std::vector<pollfd> pollfds_;
  std::vector<std::size_t> poll_client_;  ///< pollfds_[i + 1] belongs to clients_[poll_client_[i]]
  std::array<std::uint8_t, kMaxTcpAduBytes> out_{};
  LinkCounters counters_;
  std::atomic<std::uint64_t> exceptions_sent_{0}, frames_dropped_{0}, clients_refused_{0}, clients_idle_closed_{0},
      clients_framing_closed_{0};
};

}  // namespace edgepose::hal::modbus
