// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/aravis/block_id_tracker.hpp"

namespace edgepose::hal::aravis {

namespace {
constexpr std::uint64_t kIds16 = 65535;  // valid 16-bit ids: 1 .. 65535
}

std::uint64_t BlockIdTracker::observe(std::uint64_t block_id) noexcept {
  const bool first = !have_previous_;
  const std::uint64_t previous = previous_;
  have_previous_ = true;
  previous_ = block_id;
  if (first) return 0;

  std::uint64_t distance = 0;  // how far ahead of `previous` the new id is, 1 = the next one
  std::uint64_t half_range = 0;
  if (width_ == Width::bits16) {
    // Map 1..65535 onto 0..65534 and subtract on that ring.
    const std::uint64_t a = (previous - 1) % kIds16;
    const std::uint64_t b = (block_id - 1) % kIds16;
    distance = (b + kIds16 - a) % kIds16;
    half_range = kIds16 / 2;
  } else {
    distance = block_id - previous;  // wraps to a huge value when the id went backwards
    half_range = UINT64_MAX / 2;
  }
  if (distance == 0 || distance > half_range) {
    ++resyncs_;
    return 0;
  }
  return distance - 1;
}

}  // namespace edgepose::hal::aravis
