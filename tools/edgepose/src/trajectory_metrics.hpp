// SPDX-License-Identifier: Apache-2.0
/// Trajectory accuracy: ATE (with and without SE(3) alignment), KITTI-style relative errors and
/// final drift, from KITTI pose files (one row-major 3x4 matrix per line).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "edgepose/core/result.hpp"

namespace edgepose::tools {

using Trajectory = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

/// Reads a KITTI pose file. Errors: not_found, corrupt_data (line and column named).
core::Result<Trajectory> read_kitti_poses(const std::string& path);

struct TrajectoryErrors {
  std::size_t poses = 0;
  double path_length_m = 0;         ///< of the ground truth
  double ate_rmse_m = 0;            ///< positions as they are (both start at the same frame)
  double ate_rmse_aligned_m = 0;    ///< after the best rigid alignment (Horn 1987 / Umeyama 1991, no scale)
  double rpe_translation_pct = 0;   ///< KITTI devkit: mean over segments of translation error / length
  double rpe_rotation_deg_per_m = 0;
  double final_drift_m = 0;         ///< |t_est(end) - t_gt(end)|
  /// Steps where the estimate moved against the true direction of travel (the true step over
  /// 1 cm, the estimate's component along it below -1 cm): an odometry that "jumps backwards".
  std::size_t backward_steps = 0;
  /// Steps where the estimate covered less than half the true step along it (the true step
  /// over 1 cm; backward steps included): an odometry that "stands still" while the vehicle flies.
  std::size_t stalled_steps = 0;
  std::vector<double> segment_lengths_m;  ///< those the relative errors averaged over
};

/// Compares an estimate with ground truth pose by pose (same count required).
/// Relative errors use KITTI's segment lengths (100..800 m) scaled down to the path when it is
/// shorter: 10, 20, 30, 40 and 50 % of its length. Errors: invalid_argument (counts differ, < 2 poses).
core::Result<TrajectoryErrors> evaluate_trajectory(const Trajectory& estimate, const Trajectory& ground_truth);

}  // namespace edgepose::tools
