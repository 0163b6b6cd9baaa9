// SPDX-License-Identifier: Apache-2.0
#include <cerrno>
#include <ctime>

#include "edgepose/core/time.hpp"
#include "edgepose/hal/clock.hpp"

namespace edgepose::hal {

std::int64_t SteadyClock::now_ns() const noexcept { return core::monotonic_now_ns(); }

void SteadyClock::sleep_until_ns(std::int64_t t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / core::kNsPerS);
  ts.tv_nsec = static_cast<long>(t_ns % core::kNsPerS);
  // Absolute sleep: restarts after a signal without drifting.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace edgepose::hal
