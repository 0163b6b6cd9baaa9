// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/lidar_odometry/adaptive_threshold.hpp"

#include <algorithm>
#include <cmath>

namespace edgepose::est {

void AdaptiveThreshold::update(const Eigen::Isometry3d& deviation) noexcept {
  // Eq. 4: a point at max range moves by 2 r sin(theta / 2) under the rotation error theta.
  const double cos_theta = std::clamp((deviation.rotation().trace() - 1.0) / 2.0, -1.0, 1.0);
  const double theta = std::acos(cos_theta);
  const double error = deviation.translation().norm() + 2.0 * config_.max_range_m * std::sin(theta / 2.0);
  if (error > config_.min_motion_m) {
    sum_sq_ += error * error;
    ++count_;
  }
}

double AdaptiveThreshold::threshold_m() const noexcept {
  if (count_ == 0) return config_.initial_threshold_m;
  return std::min(3.0 * std::sqrt(sum_sq_ / count_), config_.max_threshold_m);  // Eq. 5, bounded
}

}  // namespace edgepose::est
