// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/centreline.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace edgepose::tunnel_sim {

namespace {
constexpr double kStraightTurnRad = 1e-12;

/// Position and heading `s` metres into a segment that starts at `p0` with heading `psi0`.
void advance(const Segment& seg, const Eigen::Vector3d& p0, double psi0, double s, Eigen::Vector3d& p,
             double& psi) noexcept {
  const double rise = s * std::tan(seg.grade_rad);
  if (std::abs(seg.turn_rad) < kStraightTurnRad) {
    psi = psi0;
    p = p0 + Eigen::Vector3d(s * std::cos(psi0), s * std::sin(psi0), rise);
    return;
  }
  const double curvature = seg.turn_rad / seg.length_m;
  psi = psi0 + curvature * s;
  p = p0 + Eigen::Vector3d((std::sin(psi) - std::sin(psi0)) / curvature,
                           (std::cos(psi0) - std::cos(psi)) / curvature, rise);
}
}  // namespace

Segment Segment::straight(double length_m, double grade_rad) noexcept { return Segment{length_m, 0.0, grade_rad}; }

Segment Segment::bend(double radius_m, double turn_rad, double grade_rad) noexcept {
  return Segment{radius_m * std::abs(turn_rad), turn_rad, grade_rad};
}

StationFrame frame_from_tangent(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& tangent) {
  StationFrame f;
  f.origin_m = origin_m;
  f.tangent = tangent.normalized();
  f.left = Eigen::Vector3d::UnitZ().cross(f.tangent).normalized();
  f.up = f.tangent.cross(f.left);
  f.heading_rad = std::atan2(f.tangent.y(), f.tangent.x());
  return f;
}

Centreline::Centreline(std::vector<Segment> segments) : segments_(std::move(segments)) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double psi = 0.0;
  for (const Segment& seg : segments_) {
    starts_m_.push_back(length_m_);
    start_points_m_.push_back(p);
    start_headings_rad_.push_back(psi);
    advance(seg, start_points_m_.back(), start_headings_rad_.back(), seg.length_m, p, psi);
    length_m_ += seg.length_m;
  }
  starts_m_.push_back(length_m_);
}

StationFrame Centreline::at(double station_m) const noexcept {
  if (segments_.empty()) return StationFrame{};
  const double s = std::clamp(station_m, 0.0, length_m_);
  const auto it = std::upper_bound(starts_m_.begin() + 1, starts_m_.end() - 1, s);
  const std::size_t i = static_cast<std::size_t>(it - starts_m_.begin()) - 1;
  const Segment& seg = segments_[i];
  Eigen::Vector3d p;
  double psi = 0.0;
  advance(seg, start_points_m_[i], start_headings_rad_[i], s - starts_m_[i], p, psi);
  const Eigen::Vector3d tangent(std::cos(psi), std::sin(psi), std::tan(seg.grade_rad));
  return frame_from_tangent(p, tangent);
}

}  // namespace edgepose::tunnel_sim
