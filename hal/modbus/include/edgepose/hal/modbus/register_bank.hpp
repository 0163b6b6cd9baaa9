// SPDX-License-Identifier: Apache-2.0
/// RegisterBank: the server's holding registers behind one mutex, and the answers to validated requests.
#pragma once

#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "edgepose/core/result.hpp"
#include "edgepose/hal/modbus/modbus_request.hpp"

namespace edgepose::hal::modbus {

/// The estimator side may read and write every register; peers only what validate_pdu()
/// allowed. Every call holds the mutex for its whole range, so one write() is atomic with
/// respect to a peer's read (a peer never sees half a pose). Only configure() allocates.
class RegisterBank {
 public:
  /// Sizes the bank (all zero). Errors: invalid_config (no registers, writable range outside
  /// the bank).
  core::Status configure(const BankLayout& layout, const char* where);

  /// Errors: invalid_argument (empty range or outside the bank).
  core::Status write(std::uint16_t address, std::span<const std::uint16_t> values, const char* where) noexcept;
  /// Errors: invalid_argument (empty range or outside the bank).
  core::Status read(std::uint16_t address, std::span<std::uint16_t> out, const char* where) const noexcept;

  /// Executes a request that validate_pdu() accepted (writes first, then reads, as 6.17 says)
  /// and writes the response PDU into `out` (at least kMaxPduBytes). Returns its size.
  std::size_t serve(const Request& request, std::span<std::uint8_t> out) noexcept;

  const BankLayout& layout() const noexcept { return layout_; }

 private:
  mutable std::mutex mutex_;
  std::vector<std::uint16_t> registers_;
  BankLayout layout_;
};

/// Writes an exception response PDU (function | 0x80, code; section 7) into out; returns 2.
std::size_t exception_pdu(std::uint8_t function, ExceptionCode code, std::span<std::uint8_t> out) noexcept;

}  // namespace edgepose::hal::modbus
