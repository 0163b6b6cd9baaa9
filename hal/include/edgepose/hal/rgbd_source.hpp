// SPDX-License-Identifier: Apache-2.0
/// RgbdSource: a producer of registered colour + depth pairs (OpenNI2, RealSense, replay).
#pragma once

#include <cstdint>

#include "edgepose/core/views.hpp"
#include "edgepose/hal/component.hpp"
#include "edgepose/hal/source_stats.hpp"

namespace edgepose::hal {

/// Pinhole intrinsics of the depth image (colour is registered to it), in pixels.
struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::uint32_t width = 0, height = 0;
};

/// A colour image and the depth map registered to it, borrowed until release().
struct RgbdFrame {
  core::ImageView color;
  core::DepthView depth;
  PinholeIntrinsics intrinsics;
  std::uint32_t buffer_id = 0;
};

class RgbdSource : public Component {
 public:
  /// Waits up to timeout_ns for the next pair. Errors as ScanSource::acquire.
  core::Result<RgbdFrame> acquire(std::int64_t timeout_ns) noexcept;
  /// Errors: invalid_argument (not lent, or released twice).
  core::Status release(const RgbdFrame& frame) noexcept;
  virtual SourceStats stats() const noexcept = 0;

 protected:
  virtual core::Result<RgbdFrame> on_acquire(std::int64_t timeout_ns) noexcept = 0;
  virtual core::Status on_release(const RgbdFrame& frame) noexcept = 0;
};

}  // namespace edgepose::hal
