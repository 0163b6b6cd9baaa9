// SPDX-License-Identifier: Apache-2.0
/// ByteChannel: the small byte pipe (UDP socket, serial line) under the MAVLink sink and bus monitor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::mavlink {

/// A datagram or stream link that carries whole MAVLink frames out and bytes in. open() may
/// allocate and block; write() and read() never allocate and never block past their bound.
class ByteChannel {
 public:
  virtual ~ByteChannel() = default;
  ByteChannel() = default;
  ByteChannel(const ByteChannel&) = delete;
  ByteChannel& operator=(const ByteChannel&) = delete;

  /// Opens (or reopens) the link. Errors: invalid_config (bad address, baud), not_found
  /// (no such device), io_error (socket/open/termios failure; sys_errno set).
  virtual core::Status open() = 0;
  /// Sends all of `bytes` (one datagram for UDP), waiting at most the channel's write timeout.
  /// Errors: invalid_state (not open), timeout (link full), disconnected (peer refused /
  /// device gone), io_error (other send failure; sys_errno set).
  virtual core::Status write(std::span<const std::uint8_t> bytes) noexcept = 0;
  /// Receives what is there, waiting up to timeout_ns for the first byte; 0 bytes on timeout.
  /// Errors: invalid_state (not open), io_error.
  virtual core::Result<std::size_t> read(std::span<std::uint8_t> out, std::int64_t timeout_ns) noexcept = 0;
  virtual void close() noexcept = 0;
  /// "udp" or "serial", for backend names and logs.
  virtual std::string_view kind() const noexcept = 0;
};

}  // namespace edgepose::hal::mavlink
