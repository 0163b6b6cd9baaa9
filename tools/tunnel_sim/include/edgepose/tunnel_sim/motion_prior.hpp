// SPDX-License-Identifier: Apache-2.0
/// A flight controller's motion estimate between sweeps, simulated: the true motion with the
/// errors of IMU + optical-flow velocity integration (a scale error and white noise), the
/// external prior that LidarOdometry holds along directions the tunnel does not constrain.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "edgepose/tunnel_sim/tunnel_simulator.hpp"

namespace edgepose::tunnel_sim {

struct MotionPriorConfig {
  double scale_error = 0.05;         ///< translation read this much long (flow scale from a wrong height)
  double translation_sigma_m = 0.01; ///< white noise per sweep and axis
  double rotation_sigma_deg = 0.05;  ///< gyro noise integrated over one sweep, per axis
  std::uint64_t seed = 11;
};

/// The prior's motion of the lidar from sweep index - 1 to sweep index (identity for index 0),
/// in the lidar frame of sweep index - 1: the same quantity as T_{i-1}^-1 T_i of ground_truth().
Eigen::Isometry3d prior_delta(const TunnelSimulator& sim, int index, const MotionPriorConfig& config) noexcept;

}  // namespace edgepose::tunnel_sim
