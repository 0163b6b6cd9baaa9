// SPDX-License-Identifier: Apache-2.0
/// PipelineInput: a board's source and the estimator it feeds, as the runner's loop sees them
/// (acquire a sample, estimate it, release it), the same for lidar scans and camera images.
#pragma once

#include <cstdint>
#include <memory>

#include "board_file.hpp"
#include "edgepose/core/pose.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/hal/component.hpp"
#include "edgepose/hal/source_stats.hpp"

namespace edgepose::tools {

class PipelineInput {
 public:
  virtual ~PipelineInput() = default;
  /// The source's lifecycle (configure, start, stop go through it).
  virtual hal::Component& source() noexcept = 0;
  /// Configures the source and checks it against the estimator (a camera's image size against
  /// the intrinsics). Errors: the source's, invalid_config for a mismatch.
  virtual core::Status configure() = 0;
  virtual hal::SourceStats stats() const noexcept = 0;
  /// Waits up to timeout_ns for one sample and holds it (a software-triggered camera is
  /// triggered first). Errors: the source's acquire() (timeout, disconnected, corrupt_data, ...).
  virtual core::Status acquire(std::int64_t timeout_ns) noexcept = 0;
  /// Host time of the held sample (the runner's latency reference).
  virtual std::int64_t held_host_ns() const noexcept = 0;
  /// Estimates the held sample; the pose carries `sequence`.
  virtual core::PoseMsg estimate(std::uint64_t sequence) noexcept = 0;
  /// Gives the held sample back to the source.
  virtual void release() noexcept = 0;
  /// Samples the estimator could not read (an image of the wrong size or format; published as
  /// status fault), and the latest reason.
  virtual std::uint64_t estimator_errors() const noexcept { return 0; }
  virtual const core::Error* last_estimator_error() const noexcept { return nullptr; }
};

/// The board's estimator and its input source, built but not configured. Errors: the
/// factories' (unsupported for a backend or estimator not built into this binary, with the
/// component's name in the message).
core::Result<std::unique_ptr<PipelineInput>> make_pipeline_input(const Board& board);

}  // namespace edgepose::tools
