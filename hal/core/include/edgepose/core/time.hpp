// SPDX-License-Identifier: Apache-2.0
/// Time stamps: the host's monotonic clock and sensor-side stamps, all in integer nanoseconds.
#pragma once

#include <cstdint>

namespace edgepose::core {

/// Which clock a sensor stamp was taken on.
enum class TimeBase : std::uint8_t {
  host_monotonic,  ///< CLOCK_MONOTONIC of this board (the default when a device has no clock)
  sensor,          ///< the device's own free-running counter, converted to ns
  ptp,             ///< IEEE 1588 / gPTP time (TAI), as GigE Vision and Ouster can provide
  replay,          ///< time recorded in a file, replayed as-is
};

/// Now on CLOCK_MONOTONIC, in ns. Never jumps, never allocates.
std::int64_t monotonic_now_ns() noexcept;

/// When a sample was taken and when the host had it.
struct Stamp {
  std::int64_t t_sample_ns = 0;  ///< exposure start / sweep start, on `base`
  std::int64_t t_host_ns = 0;    ///< host monotonic time when the data became available
  TimeBase base = TimeBase::host_monotonic;
};

/// Metadata every frame, scan or depth image carries.
struct FrameMeta {
  std::uint64_t sequence = 0;  ///< increments by one per delivered sample; gaps mean drops
  Stamp stamp;
};

constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr std::int64_t kNsPerS = 1'000'000'000;

}  // namespace edgepose::core
