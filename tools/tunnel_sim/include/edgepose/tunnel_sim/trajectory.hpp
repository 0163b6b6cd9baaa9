// SPDX-License-Identifier: Apache-2.0
/// A quadrotor flight along a roadway centreline, exact in closed form at any time.
#pragma once

#include <Eigen/Geometry>

#include "edgepose/tunnel_sim/centreline.hpp"

namespace edgepose::tunnel_sim {

/// Smooth, deterministic flight: station advances at a speed that swings sinusoidally around
/// the mean, the body sways sideways and vertically, yaw follows the centreline tangent with a
/// small wobble, and roll/pitch rock by a few degrees. Periods are mutually incommensurate so
/// the motion never repeats within a sequence. Zero speed and amplitudes give a hover.
struct TrajectoryConfig {
  double start_station_m = 5.0;
  double end_margin_m = 5.0;        ///< the sequence ends this far before the roadway's end
  double mean_speed_m_s = 2.0;
  double speed_swing_m_s = 0.6;     ///< must stay below mean_speed_m_s to keep moving forward
  double speed_period_s = 17.0;
  double height_m = 1.8;            ///< body above the floor
  double lateral_sway_m = 0.3;
  double lateral_period_s = 7.3;
  double vertical_sway_m = 0.15;
  double vertical_period_s = 4.1;
  double yaw_wobble_rad = 0.05;
  double yaw_period_s = 5.3;
  double roll_rad = 0.035;
  double roll_period_s = 3.7;
  double pitch_rad = 0.035;
  double pitch_period_s = 4.7;
};

/// Body pose along a centreline. Body frame: x forward, y left, z up.
class Trajectory {
 public:
  /// Keeps its own copy of the centreline, so it never dangles.
  Trajectory(Centreline centreline, const TrajectoryConfig& config) noexcept;

  /// Station of the body's centreline foot point at time t (t = 0 is the first sweep).
  double station_at(double t_s) const noexcept;
  /// T_world_body at time t.
  Eigen::Isometry3d pose_at(double t_s) const noexcept;
  /// First time the station reaches `station_m` (bisection on the monotone station).
  double time_at_station(double station_m) const noexcept;

 private:
  Centreline centreline_;
  TrajectoryConfig config_;
};

}  // namespace edgepose::tunnel_sim
