// SPDX-License-Identifier: Apache-2.0
/// Clock: where the runner and the watchdog get time; a mock clock makes timing tests exact.
#pragma once

#include <cstdint>

namespace edgepose::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Monotonic time in ns; never decreases.
  virtual std::int64_t now_ns() const noexcept = 0;
  /// Returns once now_ns() >= t_ns (at once if already past).
  virtual void sleep_until_ns(std::int64_t t_ns) noexcept = 0;
};

/// CLOCK_MONOTONIC.
class SteadyClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override;
  void sleep_until_ns(std::int64_t t_ns) noexcept override;
};

}  // namespace edgepose::hal
