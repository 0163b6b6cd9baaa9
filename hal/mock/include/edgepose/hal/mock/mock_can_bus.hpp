// SPDX-License-Identifier: Apache-2.0
/// MockCanBus: scripted received frames and faults, recorded sent frames.
#pragma once

#include <vector>

#include "edgepose/hal/can_bus.hpp"

namespace edgepose::hal::mock {

class MockCanBus final : public CanBus {
 public:
  /// One scripted receive() outcome.
  struct RxStep {
    enum class Kind : std::uint8_t { frame, timeout, bus_off, error_frame } kind = Kind::frame;
    CanFrame frame;
  };
  struct Config {
    std::vector<RxStep> rx_script;
    std::size_t tx_capacity = 1024;  ///< sent frames kept; more are dropped and fail with overflow
  };
  explicit MockCanBus(Config config) : config_(std::move(config)) {}

  std::string_view backend() const noexcept override { return "mock"; }
  CanStats stats() const noexcept override { return stats_; }

  const std::vector<CanFrame>& sent() const noexcept { return sent_; }
  /// Fault injection: until cleared, send() fails with disconnected (bus off).
  void set_bus_off(bool bus_off) noexcept { bus_off_ = bus_off; }

 private:
  core::Status on_configure() override;
  core::Status on_send(const CanFrame& frame, std::int64_t timeout_ns) noexcept override;
  core::Result<CanFrame> on_receive(std::int64_t timeout_ns) noexcept override;

  Config config_;
  std::vector<CanFrame> sent_;
  std::size_t rx_position_ = 0;
  bool bus_off_ = false;
  CanStats stats_;
};

}  // namespace edgepose::hal::mock
