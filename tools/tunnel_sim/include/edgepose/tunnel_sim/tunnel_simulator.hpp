// SPDX-License-Identifier: Apache-2.0
/// Lidar sweeps and ground truth of a quadrotor flying a simulated mine roadway.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "edgepose/core/views.hpp"
#include "edgepose/tunnel_sim/lidar_model.hpp"
#include "edgepose/tunnel_sim/trajectory.hpp"
#include "edgepose/tunnel_sim/tunnel_config.hpp"
#include "edgepose/tunnel_sim/tunnel_geometry.hpp"

namespace edgepose::tunnel_sim {

/// Lidar on top of the body, 15 cm above its centre, axes aligned.
Eigen::Isometry3d default_T_body_lidar();

/// Everything one simulated sequence needs; the presets fill it (see presets.hpp).
struct SimConfig {
  TunnelConfig tunnel;
  LidarModel lidar = vlp16();
  TrajectoryConfig trajectory;
  Eigen::Isometry3d T_body_lidar = default_T_body_lidar();
};

/// Counts from one sweep.
struct SweepStats {
  double t_start_s = 0.0;  ///< sweep start, seconds since the first sweep
  int rays = 0;
  int returns = 0;         ///< points written
  int dropouts = 0;        ///< returns removed by the dropout probability
  int no_return = 0;       ///< rays that hit nothing within [min_range, max_range]
};

/// Generates sweep i at t = i * sweep_period_s. Every sweep is a pure function of the config
/// and its index (noise is hashed from seed, sweep and ray), so sweeps can be produced in any
/// order or in parallel with identical results.
class TunnelSimulator {
 public:
  explicit TunnelSimulator(const SimConfig& config);

  /// Fills `out` (cleared first) with sweep `index`'s returns in firing order. Each point is in
  /// the lidar frame at its firing time (with distortion off: the sweep-start frame), with
  /// t_rel_s since the sweep start and ring by elevation.
  SweepStats sweep(int index, std::vector<core::Point>& out) const;

  /// Pose of the lidar at sweep `index`'s start in the first sweep's lidar frame
  /// (KITTI poses.txt convention: identity for index 0).
  Eigen::Isometry3d ground_truth(int index) const noexcept;
  /// T_first_lidar at any time, e.g. a point's firing time for deskewing checks.
  Eigen::Isometry3d T_first_lidar(double t_s) const noexcept;
  /// T_world_lidar at any time (world: the roadway's frame, origin at station 0 on the floor).
  Eigen::Isometry3d T_world_lidar(double t_s) const noexcept;

  /// Start time of sweep `index`.
  double sweep_start_s(int index) const noexcept;
  /// Sweeps until the flight reaches the roadway's end margin (INT_MAX for a hover).
  int sweep_count() const noexcept;
  /// First sweep starting at or past `station_m`.
  int sweep_at_station(double station_m) const noexcept;

  const SimConfig& config() const noexcept { return config_; }
  const TunnelGeometry& geometry() const noexcept { return geometry_; }
  const Trajectory& trajectory() const noexcept { return trajectory_; }

 private:
  SimConfig config_;
  TunnelGeometry geometry_;
  Trajectory trajectory_;
  Eigen::Isometry3d T_lidar0_world_;
  std::vector<double> cos_elevation_;
  std::vector<double> sin_elevation_;
};

}  // namespace edgepose::tunnel_sim
