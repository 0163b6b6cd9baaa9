// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/scan_centroid.hpp"

#include <cmath>
#include <limits>

namespace edgepose::est {

ScanCentroid::Result ScanCentroid::update(const core::PointsView& scan) const noexcept {
  Result result;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  const double max_r2 = double{config_.max_range_m} * config_.max_range_m;
  for (const core::Point& p : scan.points) {
    const Eigen::Vector3d v(p.x_m, p.y_m, p.z_m);
    if (!v.allFinite() || v.squaredNorm() > max_r2) continue;
    sum += v;
    sum_sq += v * v.transpose();
    ++result.points_used;
  }
  if (result.points_used < config_.min_points) return result;
  const double n = static_cast<double>(result.points_used);
  result.centroid_m = sum / n;
  result.spread_m2 = sum_sq / n - result.centroid_m * result.centroid_m.transpose();
  result.status = core::PoseStatus::ok;
  return result;
}

core::PoseMsg ScanCentroid::to_pose(const Result& result, const core::FrameMeta& meta, std::uint64_t sequence) noexcept {
  core::PoseMsg pose;
  pose.parent = "sensor";
  pose.child = "centroid";
  pose.T_parent_child.setIdentity();
  pose.T_parent_child.translation() = result.centroid_m;
  pose.status = result.status;
  pose.sequence = sequence;
  pose.t_capture_ns = meta.stamp.t_sample_ns;
  if (result.status == core::PoseStatus::ok) {
    pose.covariance.topLeftCorner<3, 3>() = result.spread_m2 / static_cast<double>(result.points_used);
    pose.covariance.topRightCorner<3, 3>().setZero();
    pose.covariance.bottomLeftCorner<3, 3>().setZero();
    // A centroid says nothing about orientation: leave those entries NaN.
    pose.quality = 1.0f;
  }
  return pose;
}

}  // namespace edgepose::est
