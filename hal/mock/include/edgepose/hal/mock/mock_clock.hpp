// SPDX-License-Identifier: Apache-2.0
/// MockClock: time that moves only when told to, so watchdog and pacing tests are exact.
#pragma once

#include <atomic>

#include "edgepose/hal/clock.hpp"

namespace edgepose::hal::mock {

class MockClock final : public Clock {
 public:
  explicit MockClock(std::int64_t start_ns = 0) : now_ns_(start_ns) {}
  std::int64_t now_ns() const noexcept override { return now_ns_.load(); }
  /// Jumps straight to t_ns (sleeping costs no real time).
  void sleep_until_ns(std::int64_t t_ns) noexcept override;
  void advance_ns(std::int64_t dt_ns) noexcept { now_ns_ += dt_ns; }

 private:
  std::atomic<std::int64_t> now_ns_;
};

}  // namespace edgepose::hal::mock
