// SPDX-License-Identifier: Apache-2.0
/// FrameEstimator: what the runner calls per image, whichever image estimator the board names.
#pragma once

#include <cstdint>
#include <memory>

#include "board_file.hpp"
#include "edgepose/core/pose.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/core/views.hpp"

namespace edgepose::tools {

class FrameEstimator {
 public:
  virtual ~FrameEstimator() = default;
  /// One image in, one pose out; the image is borrowed for the call only. An image the
  /// estimator cannot read (pixel format, a size other than its intrinsics') gives status
  /// `fault` without a pose, counted in errors(). No allocation in our code (the estimator's
  /// guarantee; OpenCV's internal allocations are marked in its alloc test).
  virtual core::PoseMsg update(const core::ImageView& image, std::uint64_t sequence) noexcept = 0;
  virtual std::uint64_t errors() const noexcept = 0;
  /// The latest refused image's reason (valid once errors() > 0).
  virtual const core::Error& last_error() const noexcept = 0;
  /// The image size it reads (its intrinsics'); 0 x 0: any.
  virtual std::uint32_t width() const noexcept = 0;
  virtual std::uint32_t height() const noexcept = 0;
};

/// Builds the board's image estimator (`planar-target`, `binpick-pnp`): reads the template (or
/// the hand-eye) and the intrinsics and sizes its workspace. Errors: unsupported (an estimator
/// not built into this binary), not_found / corrupt_data (template, HE.yaml or K.yaml),
/// invalid_argument (a featureless template, a camera larger than capacities.max_image_width/height).
core::Result<std::unique_ptr<FrameEstimator>> make_frame_estimator(const Board& board);

}  // namespace edgepose::tools
