// SPDX-License-Identifier: Apache-2.0
/// SocketCanBus: classic CAN on a Linux SocketCAN interface (can0, vcan0) through a CAN_RAW socket.
///
/// Only built when EDGEPOSE_WITH_SOCKETCAN resolves on (linux/can/raw.h). Error frames are
/// subscribed with CAN_RAW_ERR_FILTER and counted (CanStats, CanErrorCounters), never delivered.
/// Bus-off recovery is the kernel's (`ip link set can0 type can restart-ms 100`, docs/can.md):
/// after a bus-off error frame send() fails fast with disconnected until a "restarted" error
/// frame or any data frame shows the controller is back.
#pragma once

#include <cstdint>
#include <string>

#include "edgepose/hal/can_bus.hpp"
#include "edgepose/hal/socketcan/can_error_frame.hpp"

namespace edgepose::hal::socketcan {

class SocketCanBus final : public CanBus {
 public:
  struct Config {
    std::string interface = "can0";            ///< network interface name (at most 15 characters)
    bool receive_own_frames = false;           ///< CAN_RAW_RECV_OWN_MSGS: receive() also returns what this socket sent
    std::uint32_t error_classes = kErrAllClasses;  ///< CAN_RAW_ERR_FILTER mask (kErr* bits); 0: no error frames
  };
  explicit SocketCanBus(Config config) : config_(std::move(config)) {}
  ~SocketCanBus() override;

  std::string_view backend() const noexcept override { return "socketcan"; }
  CanStats stats() const noexcept override { return stats_; }
  const CanErrorCounters& error_counters() const noexcept { return errors_; }
  /// start() calls that opened the socket after the first (reconnects after stop()).
  std::uint64_t reconnects() const noexcept { return reconnects_; }

 private:
  /// Checks the settings. Errors: invalid_config (empty or too long interface name).
  core::Status on_configure() override;
  /// Opens a CAN_RAW socket bound to the interface (it may have appeared since configure).
  /// Errors: unsupported (kernel without AF_CAN: modprobe can-raw), not_found (no such
  /// interface), disconnected (interface down), io_error (socket options, bind).
  core::Status on_start() override;
  void on_stop() noexcept override;
  /// Errors: invalid_state, disconnected (interface down, bus off; tx_errors), timeout (tx
  /// queue full past the deadline; timeouts and tx_errors), io_error (tx_errors).
  core::Status on_send(const CanFrame& frame, std::int64_t timeout_ns) noexcept override;
  /// Errors: invalid_state, timeout (counted), disconnected (interface went down, also when
  /// found at the deadline; a bus-off error frame, counted in bus_off), io_error.
  core::Result<CanFrame> on_receive(std::int64_t timeout_ns) noexcept override;
  void close_socket() noexcept;
  /// SIOCGIFFLAGS: is the interface still there and up? (a syscall, no allocation)
  bool link_up() const noexcept;

  Config config_;
  int fd_ = -1;
  bool bus_off_ = false;
  std::uint64_t starts_ = 0;
  std::uint64_t reconnects_ = 0;
  CanStats stats_;
  CanErrorCounters errors_;
};

}  // namespace edgepose::hal::socketcan
