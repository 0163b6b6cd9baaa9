// SPDX-License-Identifier: Apache-2.0
/// ScanEstimator: what the runner calls per sweep, whichever estimator the board names.
#pragma once

#include <memory>

#include "board_file.hpp"
#include "edgepose/core/pose.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/core/views.hpp"

namespace edgepose::tools {

class ScanEstimator {
 public:
  virtual ~ScanEstimator() = default;
  /// One sweep in, one pose out; never allocates (the estimators' own guarantee).
  virtual core::PoseMsg update(const core::PointsView& scan, std::uint64_t sequence) noexcept = 0;
};

/// Builds the board's estimator (`scan-centroid` or `lidar-odometry`), sized by its capacities.
/// Errors: invalid_config (a config file the estimator names is wrong), not_found.
core::Result<std::unique_ptr<ScanEstimator>> make_scan_estimator(const Board& board);

}  // namespace edgepose::tools
