// SPDX-License-Identifier: Apache-2.0
/// ModbusLink: a bank of 16-bit holding registers shared with a Modbus peer.
#pragma once

#include <cstdint>
#include <span>

#include "edgepose/hal/component.hpp"

namespace edgepose::hal {

struct ModbusStats {
  std::uint64_t writes = 0;        ///< write_registers() calls that succeeded
  std::uint64_t reads = 0;         ///< read_registers() calls that succeeded
  std::uint64_t peer_requests = 0; ///< requests served to / sent to the peer
  std::uint64_t errors = 0;        ///< failed calls (link down, exception responses)
  std::uint64_t rejected = 0;      ///< malformed or illegal peer requests refused
  std::uint64_t reconnects = 0;
};

/// In server mode the bank is ours and peers read it (and write its command registers); in
/// client mode the bank is the PLC's and we write into it. Either way the estimator side
/// sees the same two calls. Addresses are 0-based register numbers.
class ModbusLink : public Component {
 public:
  /// Writes values at [address, address + size). Errors: invalid_state, invalid_argument
  /// (range outside the bank), disconnected / io_error (client: the PLC is unreachable).
  core::Status write_registers(std::uint16_t address, std::span<const std::uint16_t> values) noexcept;
  /// Reads [address, address + size) into out. Errors as write_registers.
  core::Status read_registers(std::uint16_t address, std::span<std::uint16_t> out) noexcept;
  /// Serves (server) or keeps alive (client) for up to timeout_ns. Errors: invalid_state,
  /// io_error, disconnected.
  core::Status poll(std::int64_t timeout_ns) noexcept;
  virtual ModbusStats stats() const noexcept = 0;

 protected:
  virtual core::Status on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept = 0;
  virtual core::Status on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept = 0;
  virtual core::Status on_poll(std::int64_t timeout_ns) noexcept = 0;
};

}  // namespace edgepose::hal
