// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/modbus/register_bank.hpp"

#include <algorithm>

namespace edgepose::hal::modbus {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

bool in_range(std::size_t bank, std::uint16_t address, std::size_t count) noexcept {
  return count > 0 && std::size_t{address} + count <= bank;
}

void put16(std::span<std::uint8_t> out, std::size_t at, std::uint16_t v) noexcept {
  out[at] = static_cast<std::uint8_t>(v >> 8);
  out[at + 1] = static_cast<std::uint8_t>(v & 0xFF);
}

}  // namespace

core::Status RegisterBank::configure(const BankLayout& layout, const char* where) {
  if (layout.register_count == 0) return fail(make_error(Errc::invalid_config, where, "register_count must be > 0"));
  if (layout.writable_count > 0 &&
      std::uint32_t{layout.writable_first} + layout.writable_count > layout.register_count) {
    return fail(make_error(Errc::invalid_config, where, "writable range %u+%u outside bank of %u registers",
                           unsigned{layout.writable_first}, unsigned{layout.writable_count},
                           unsigned{layout.register_count}));
  }
  const std::lock_guard lock(mutex_);
  layout_ = layout;
  registers_.assign(layout.register_count, 0);
  return {};
}

core::Status RegisterBank::write(std::uint16_t address, std::span<const std::uint16_t> values,
                                 const char* where) noexcept {
  const std::lock_guard lock(mutex_);
  if (!in_range(registers_.size(), address, values.size())) {
    return fail(make_error(Errc::invalid_argument, where, "registers %u+%zu outside bank of %zu", unsigned{address},
                           values.size(), registers_.size()));
  }
  std::copy(values.begin(), values.end(), registers_.begin() + address);
  return {};
}

core::Status RegisterBank::read(std::uint16_t address, std::span<std::uint16_t> out, const char* where) const noexcept {
  const std::lock_guard lock(mutex_);
  if (!in_range(registers_.size(), address, out.size())) {
    return fail(make_error(Errc::invalid_argument, where, "registers %u+%zu outside bank of %zu", unsigned{address},
                           out.size(), registers_.size()));
  }
  std::copy_n(registers_.begin() + address, out.size(), out.begin());
  return {};
}

std::size_t RegisterBank::serve(const Request& r, std::span<std::uint8_t> out) noexcept {
  const std::lock_guard lock(mutex_);
  // validate_pdu() checked the ranges against this layout; re-check so that a caller mixing
  // layouts cannot index past the bank.
  if ((r.write_quantity > 0 && !in_range(registers_.size(), r.write_address, r.write_quantity)) ||
      (r.read_quantity > 0 && !in_range(registers_.size(), r.read_address, r.read_quantity)) ||
      r.write_data.size() != 2U * r.write_quantity) {
    return exception_pdu(static_cast<std::uint8_t>(r.function), ExceptionCode::illegal_data_address, out);
  }
  for (std::size_t i = 0; i < r.write_quantity; ++i) {
    registers_[r.write_address + i] = static_cast<std::uint16_t>((r.write_data[2 * i] << 8) | r.write_data[2 * i + 1]);
  }
  out[0] = static_cast<std::uint8_t>(r.function);
  switch (r.function) {
    case FunctionCode::write_single:  // 6.6: the response echoes the request
      put16(out, 1, r.write_address);
      put16(out, 3, registers_[r.write_address]);
      return 5;
    case FunctionCode::write_multiple:  // 6.12: address and quantity
      put16(out, 1, r.write_address);
      put16(out, 3, r.write_quantity);
      return 5;
    case FunctionCode::read_holding:
    case FunctionCode::read_input:
    case FunctionCode::read_write_multiple:  // 6.3 / 6.4 / 6.17: byte count, values
      out[1] = static_cast<std::uint8_t>(2 * r.read_quantity);
      for (std::size_t i = 0; i < r.read_quantity; ++i) put16(out, 2 + 2 * i, registers_[r.read_address + i]);
      return 2 + 2U * r.read_quantity;
  }
  return exception_pdu(static_cast<std::uint8_t>(r.function), ExceptionCode::illegal_function, out);
}

std::size_t exception_pdu(std::uint8_t function, ExceptionCode code, std::span<std::uint8_t> out) noexcept {
  out[0] = static_cast<std::uint8_t>(function | 0x80);
  out[1] = static_cast<std::uint8_t>(code);
  return 2;
}

}  // namespace edgepose::hal::modbus
