// SPDX-License-Identifier: Apache-2.0
/// ScanCentroid: the placeholder estimator the host-sim board runs until lidar odometry lands:
/// the pose of a scan's centroid in the sensor frame, with the spread of the points as covariance.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "edgepose/core/pose.hpp"
#include "edgepose/core/views.hpp"

namespace edgepose::est {

class ScanCentroid {
 public:
  struct Config {
    std::size_t min_points = 10;  ///< fewer finite points: status no_target
    float max_range_m = 200.0f;   ///< points farther away are ignored
  };
  struct Result {
    Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
    Eigen::Matrix3d spread_m2 = Eigen::Matrix3d::Zero();  ///< covariance of the points
    std::size_t points_used = 0;
    core::PoseStatus status = core::PoseStatus::no_target;
  };

  explicit ScanCentroid(Config config) : config_(config) {}
  /// Never allocates; O(n).
  Result update(const core::PointsView& scan) const noexcept;
  /// The result as a PoseMsg of `sensor` in `parent`; the covariance of the centroid is
  /// spread / n (the standard error of a mean), rotation unknown (NaN).
  static core::PoseMsg to_pose(const Result& result, const core::FrameMeta& meta, std::uint64_t sequence) noexcept;

 private:
  Config config_;
};

}  // namespace edgepose::est
