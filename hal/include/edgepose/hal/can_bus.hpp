// SPDX-License-Identifier: Apache-2.0
/// CanBus: classic CAN 2.0 frames in and out (SocketCAN, CAN-over-UDP, replayed candump logs).
#pragma once

#include <array>
#include <cstdint>

#include "edgepose/hal/component.hpp"

namespace edgepose::hal {

struct CanFrame {
  std::uint32_t id = 0;        ///< 11-bit standard or 29-bit extended identifier
  bool extended = false;
  bool remote = false;         ///< RTR frame (no payload)
  std::uint8_t dlc = 0;        ///< 0..8 payload bytes
  std::array<std::uint8_t, 8> data{};
  std::int64_t t_host_ns = 0;  ///< receive time (host monotonic); 0 on frames to send
};

struct CanStats {
  std::uint64_t tx = 0;
  std::uint64_t rx = 0;
  std::uint64_t tx_errors = 0;     ///< sends that failed (buffer full, bus off)
  std::uint64_t rx_corrupt = 0;    ///< malformed frames rejected
  std::uint64_t error_frames = 0;  ///< error frames seen on the bus
  std::uint64_t bus_off = 0;       ///< bus-off events
  std::uint64_t timeouts = 0;
};

class CanBus : public Component {
 public:
  /// Queues one frame. Errors: invalid_state, invalid_argument (dlc > 8, id out of range),
  /// timeout (tx queue full past the deadline), disconnected (bus off / interface down).
  core::Status send(const CanFrame& frame, std::int64_t timeout_ns) noexcept;
  /// Waits for one frame. Errors: invalid_state, timeout, disconnected, corrupt_data,
  /// end_of_stream (replay finished).
  core::Result<CanFrame> receive(std::int64_t timeout_ns) noexcept;
  virtual CanStats stats() const noexcept = 0;

 protected:
  virtual core::Status on_send(const CanFrame& frame, std::int64_t timeout_ns) noexcept = 0;
  virtual core::Result<CanFrame> on_receive(std::int64_t timeout_ns) noexcept = 0;
};

}  // namespace edgepose::hal
