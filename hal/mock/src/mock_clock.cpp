// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_clock.hpp"

namespace edgepose::hal::mock {

void MockClock::sleep_until_ns(std::int64_t t_ns) noexcept {
  std::int64_t now = now_ns_.load();
  while (now < t_ns && !now_ns_.compare_exchange_weak(now, t_ns)) {
  }
}

}  // namespace edgepose::hal::mock
