// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_modbus_link.hpp"

#include <algorithm>

namespace edgepose::hal::mock {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
bool in_bank(std::size_t bank, std::uint16_t address, std::size_t count) {
  return count > 0 && std::size_t{address} + count <= bank;
}
}  // namespace

core::Status MockModbusLink::on_configure() {
  if (config_.register_count == 0) {
    return fail(make_error(Errc::invalid_config, "mock_modbus", "register_count must be > 0"));
  }
  bank_.assign(config_.register_count, 0);
  return {};
}

void MockModbusLink::set_link_down(bool down) noexcept {
  if (down_ && !down) ++stats_.reconnects;
  down_ = down;
}

core::Status MockModbusLink::check(std::uint16_t address, std::size_t count, const char* where) noexcept {
  if (down_) {
    ++stats_.errors;
    return fail(make_error(Errc::disconnected, where, "link down"));
  }
  if (!in_bank(bank_.size(), address, count)) {
    ++stats_.errors;
    return fail(make_error(Errc::invalid_argument, where, "registers %u+%zu outside bank of %zu", address, count,
                           bank_.size()));
  }
  return {};
}

core::Status MockModbusLink::on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept {
  EDGEPOSE_TRY(check(address, values.size(), "mock_modbus write"));
  std::copy(values.begin(), values.end(), bank_.begin() + address);
  ++stats_.writes;
  return {};
}

core::Status MockModbusLink::on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept {
  EDGEPOSE_TRY(check(address, out.size(), "mock_modbus read"));
  std::copy_n(bank_.begin() + address, out.size(), out.begin());
  ++stats_.reads;
  return {};
}

core::Status MockModbusLink::on_poll(std::int64_t /*timeout_ns*/) noexcept {
  if (down_) {
    ++stats_.errors;
    return fail(make_error(Errc::disconnected, "mock_modbus poll", "link down"));
  }
  return {};
}

bool MockModbusLink::peer_read(std::uint16_t address, std::span<std::uint16_t> out) const noexcept {
  if (!in_bank(bank_.size(), address, out.size())) return false;
  std::copy_n(bank_.begin() + address, out.size(), out.begin());
  return true;
}

bool MockModbusLink::peer_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept {
  if (!in_bank(bank_.size(), address, values.size())) return false;
  std::copy(values.begin(), values.end(), bank_.begin() + address);
  ++stats_.peer_requests;
  return true;
}

}  // namespace edgepose::hal::mock
