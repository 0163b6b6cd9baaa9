// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace edgepose::tunnel_sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr int kBisectionSteps = 60;

double wave(double amplitude, double period_s, double t_s, double phase_rad = 0.0) noexcept {
  return period_s > 0.0 ? amplitude * std::sin(kTwoPi * t_s / period_s + phase_rad) : 0.0;
}
}  // namespace

Trajectory::Trajectory(Centreline centreline, const TrajectoryConfig& config) noexcept
    : centreline_(std::move(centreline)), config_(config) {}

double Trajectory::station_at(double t_s) const noexcept {
  // Integral of v(t) = mean + swing sin(2 pi t / T): smooth, and the speed starts at the mean.
  double s = config_.start_station_m + config_.mean_speed_m_s * t_s;
  if (config_.speed_period_s > 0.0) {
    const double w = kTwoPi / config_.speed_period_s;
    s += config_.speed_swing_m_s / w * (1.0 - std::cos(w * t_s));
  }
  return s;
}

Eigen::Isometry3d Trajectory::pose_at(double t_s) const noexcept {
  const StationFrame f = centreline_.at(station_at(t_s));
  const double lateral_m = wave(config_.lateral_sway_m, config_.lateral_period_s, t_s);
  const double vertical_m = wave(config_.vertical_sway_m, config_.vertical_period_s, t_s, 1.0);
  const double yaw = f.heading_rad + wave(config_.yaw_wobble_rad, config_.yaw_period_s, t_s, 2.0);
  const double pitch = wave(config_.pitch_rad, config_.pitch_period_s, t_s, 0.5);
  const double roll = wave(config_.roll_rad, config_.roll_period_s, t_s, 1.5);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = f.origin_m + lateral_m * f.left + (config_.height_m + vertical_m) * f.up;
  return T;
}

double Trajectory::time_at_station(double station_m) const noexcept {
  if (config_.mean_speed_m_s <= 0.0 || station_m <= config_.start_station_m) return 0.0;
  double lo = 0.0;
  const double slowest_m_s = std::max(config_.mean_speed_m_s - config_.speed_swing_m_s, 0.1 * config_.mean_speed_m_s);
  double hi = (station_m - config_.start_station_m) / slowest_m_s + 1.0;
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double mid = 0.5 * (lo + hi);
    (station_at(mid) < station_m ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace edgepose::tunnel_sim
