// SPDX-License-Identifier: Apache-2.0
/// MockModbusLink: an in-memory register bank with a simulated peer and link faults.
#pragma once

#include <vector>

#include "edgepose/hal/modbus_link.hpp"

namespace edgepose::hal::mock {

class MockModbusLink final : public ModbusLink {
 public:
  struct Config {
    std::uint16_t register_count = 256;
  };
  explicit MockModbusLink(Config config) : config_(config) {}

  std::string_view backend() const noexcept override { return "mock"; }
  ModbusStats stats() const noexcept override { return stats_; }

  /// The peer's side: what a PLC would read, and a PLC writing (e.g. the trigger register).
  /// Return false when the range is outside the bank.
  bool peer_read(std::uint16_t address, std::span<std::uint16_t> out) const noexcept;
  bool peer_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept;
  /// Fault injection: while down, every call fails with disconnected; coming back counts a reconnect.
  void set_link_down(bool down) noexcept;

 private:
  core::Status on_configure() override;
  core::Status on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept override;
  core::Status on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept override;
  core::Status on_poll(std::int64_t timeout_ns) noexcept override;
  core::Status check(std::uint16_t address, std::size_t count, const char* where) noexcept;

  Config config_;
  std::vector<std::uint16_t> bank_;
  bool down_ = false;
  ModbusStats stats_;
};

}  // namespace edgepose::hal::mock
