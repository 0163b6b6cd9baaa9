// SPDX-License-Identifier: Apache-2.0
/// FrameSource: a producer of 2D images (GigE / CSI / USB cameras, replayed image folders).
#pragma once

#include <cstdint>

#include "edgepose/core/views.hpp"
#include "edgepose/hal/component.hpp"
#include "edgepose/hal/source_stats.hpp"

namespace edgepose::hal {

/// One image, borrowed from the source's buffer pool until release().
struct Frame {
  core::ImageView image;
  std::uint32_t buffer_id = 0;
};

class FrameSource : public Component {
 public:
  /// Waits up to timeout_ns for the next image. Errors as ScanSource::acquire.
  core::Result<Frame> acquire(std::int64_t timeout_ns) noexcept;
  /// Errors: invalid_argument (not lent, or released twice).
  core::Status release(const Frame& frame) noexcept;
  virtual SourceStats stats() const noexcept = 0;

 protected:
  virtual core::Result<Frame> on_acquire(std::int64_t timeout_ns) noexcept = 0;
  virtual core::Status on_release(const Frame& frame) noexcept = 0;
};

}  // namespace edgepose::hal
