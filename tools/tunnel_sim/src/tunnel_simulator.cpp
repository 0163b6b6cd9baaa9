// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/tunnel_simulator.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include "edgepose/tunnel_sim/hash_random.hpp"

namespace edgepose::tunnel_sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxIntensity = 255.0;
/// Lambertian-ish return: a floor so grazing hits stay visible, the rest by incidence cosine.
constexpr double kAmbientShare = 0.25;

double reflectivity(Material m) noexcept {
  switch (m) {
    case Material::steel: return 0.75;  // painted steel sets stand out, as on real mine scans
    case Material::duct: return 0.55;   // PVC vent bag / pipe
    default: return 0.3;                // dusty rock and shotcrete
  }
}
}  // namespace

Eigen::Isometry3d default_T_body_lidar() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.0, 0.0, 0.15);
  return T;
}

TunnelSimulator::TunnelSimulator(const SimConfig& config)
    : config_(config),
      geometry_(config.tunnel),
      trajectory_(geometry_.centreline(), config.trajectory),
      T_lidar0_world_(T_world_lidar(0.0).inverse()) {
  for (const Beam& b : config_.lidar.beams) {
    cos_elevation_.push_back(std::cos(b.elevation_rad));
    sin_elevation_.push_back(std::sin(b.elevation_rad));
  }
}

Eigen::Isometry3d TunnelSimulator::T_world_lidar(double t_s) const noexcept {
  return trajectory_.pose_at(t_s) * config_.T_body_lidar;
}

Eigen::Isometry3d TunnelSimulator::T_first_lidar(double t_s) const noexcept { return T_lidar0_world_ * T_world_lidar(t_s); }

Eigen::Isometry3d TunnelSimulator::ground_truth(int index) const noexcept { return T_first_lidar(sweep_start_s(index)); }

double TunnelSimulator::sweep_start_s(int index) const noexcept { return index * config_.lidar.sweep_period_s; }

int TunnelSimulator::sweep_count() const noexcept {
  if (config_.trajectory.mean_speed_m_s <= 0.0) return INT_MAX;
  const double end_station_m = geometry_.centreline().length_m() - config_.trajectory.end_margin_m;
  const double flight_s = trajectory_.time_at_station(end_station_m);
  return std::max(0, static_cast<int>(std::floor(flight_s / config_.lidar.sweep_period_s)));
}

int TunnelSimulator::sweep_at_station(double station_m) const noexcept {
  return static_cast<int>(std::ceil(trajectory_.time_at_station(station_m) / config_.lidar.sweep_period_s));
}

SweepStats TunnelSimulator::sweep(int index, std::vector<core::Point>& out) const {
  const LidarModel& lidar = config_.lidar;
  const int columns = lidar.columns_per_sweep;
  const std::size_t beams = lidar.beams.size();
  SweepStats stats;
  stats.t_start_s = sweep_start_s(index);
  stats.rays = lidar.rays_per_sweep();
  out.clear();
  out.reserve(static_cast<std::size_t>(stats.rays));

  // Distortion: exact poses at column starts, interpolated for each laser's few-microsecond
  // offset inside its column (the pose changes by well under a millimetre there).
  const Eigen::Isometry3d T_start = T_world_lidar(stats.t_start_s);
  std::vector<Eigen::Vector3d> column_origin;
  std::vector<Eigen::Quaterniond> column_rotation;
  if (lidar.motion_distortion) {
    column_origin.reserve(static_cast<std::size_t>(columns) + 1);
    column_rotation.reserve(static_cast<std::size_t>(columns) + 1);
    for (int j = 0; j <= columns; ++j) {
      const Eigen::Isometry3d T = T_world_lidar(stats.t_start_s + j * lidar.column_period_s());
      column_origin.push_back(T.translation());
      column_rotation.emplace_back(T.linear());
    }
  }

  int piece_hint = -1;
  for (int j = 0; j < columns; ++j) {
    const double azimuth = kPi - 2.0 * kPi * j / columns;  // clockwise from the rear
    const double ca = std::cos(azimuth);
    const double sa = std::sin(azimuth);
    for (std::size_t b = 0; b < beams; ++b) {
      const Beam& beam = lidar.beams[b];
      const Eigen::Vector3d dir_lidar(cos_elevation_[b] * ca, cos_elevation_[b] * sa, sin_elevation_[b]);
      const double t_rel_s = j * lidar.column_period_s() + beam.firing_offset_s;
      HashRandom rnd(lidar.seed, static_cast<std::uint64_t>(index),
                     static_cast<std::uint64_t>(j) * beams + b);
      if (rnd.uniform() < lidar.dropout_probability) {
        ++stats.dropouts;
        continue;
      }
      Eigen::Vector3d origin;
      Eigen::Vector3d dir_world;
      if (lidar.motion_distortion) {
        const auto c = static_cast<std::size_t>(j);
        const double frac = beam.firing_offset_s / lidar.column_period_s();
        origin = column_origin[c] + frac * (column_origin[c + 1] - column_origin[c]);
        dir_world = column_rotation[c].slerp(frac, column_rotation[c + 1]) * dir_lidar;
      } else {
        origin = T_start.translation();
        dir_world = T_start.linear() * dir_lidar;
      }
      RayHit hit;
      if (!geometry_.cast(origin, dir_world, lidar.max_range_m, piece_hint, hit)) {
        ++stats.no_return;
        continue;
      }
      const double range_m = hit.range_m + lidar.range_sigma_m * rnd.normal();
      if (range_m < lidar.min_range_m || range_m > lidar.max_range_m) {
        ++stats.no_return;
        continue;
      }
      const double cos_incidence = std::abs(dir_world.dot(hit.normal));
      const double intensity =
          kMaxIntensity * reflectivity(hit.material) * (kAmbientShare + (1.0 - kAmbientShare) * cos_incidence);
      const Eigen::Vector3d p = range_m * dir_lidar;
      out.push_back(core::Point{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                                static_cast<float>(intensity), static_cast<float>(t_rel_s), beam.ring});
    }
  }
  stats.returns = static_cast<int>(out.size());
  return stats;
}

}  // namespace edgepose::tunnel_sim
