// SPDX-License-Identifier: Apache-2.0
/// ScanSource: a producer of 3D point sweeps (lidar, depth camera, replayed files).
#pragma once

#include <cstdint>

#include "edgepose/core/views.hpp"
#include "edgepose/hal/component.hpp"
#include "edgepose/hal/source_stats.hpp"

namespace edgepose::hal {

/// One sweep, borrowed from the source until release().
struct Scan {
  core::PointsView view;
  std::uint32_t buffer_id = 0;
};

class ScanSource : public Component {
 public:
  /// Waits up to timeout_ns for the next sweep. Errors: invalid_state (not running), timeout,
  /// disconnected, corrupt_data (sample rejected, counted; the next call may succeed),
  /// end_of_stream (replay finished), busy (every buffer lent: release first).
  core::Result<Scan> acquire(std::int64_t timeout_ns) noexcept;
  /// Gives a sweep's buffer back. Errors: invalid_argument (not lent, or released twice).
  core::Status release(const Scan& scan) noexcept;
  virtual SourceStats stats() const noexcept = 0;

 protected:
  virtual core::Result<Scan> on_acquire(std::int64_t timeout_ns) noexcept = 0;
  virtual core::Status on_release(const Scan& scan) noexcept = 0;
};

}  // namespace edgepose::hal
