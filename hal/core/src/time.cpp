// SPDX-License-Identifier: Apache-2.0
#include "edgepose/core/time.hpp"

#include <time.h>

namespace edgepose::core {

std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

}  // namespace edgepose::core
