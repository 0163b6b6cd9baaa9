// SPDX-License-Identifier: Apache-2.0
/// A roadway centreline of straight segments and circular bends, evaluated by station.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace edgepose::tunnel_sim {

/// One piece of centreline. Lengths are horizontal (plan) lengths; the grade adds rise on top,
/// so a station is the plan distance along the centreline (gentle grades make this ~exact).
struct Segment {
  double length_m = 10.0;  ///< plan length of the straight or of the bend's arc
  double turn_rad = 0.0;   ///< heading change over the segment, left positive; 0 is straight
  double grade_rad = 0.0;  ///< climb angle, positive uphill

  /// A straight of `length_m`.
  static Segment straight(double length_m, double grade_rad = 0.0) noexcept;
  /// A circular bend of `radius_m` turning `turn_rad` (left positive).
  static Segment bend(double radius_m, double turn_rad, double grade_rad = 0.0) noexcept;
};

/// The frame of the roadway at a station: origin on the floor at the centreline.
struct StationFrame {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();  ///< unit, along the roadway (with grade)
  Eigen::Vector3d left = Eigen::Vector3d::UnitY();     ///< unit, horizontal, section +u
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();       ///< unit, tangent x left, section +v
  double heading_rad = 0.0;                            ///< plan heading of the tangent
};

/// Segments laid end to end from the world origin heading along +x.
class Centreline {
 public:
  explicit Centreline(std::vector<Segment> segments);

  /// Total plan length.
  double length_m() const noexcept { return length_m_; }
  /// Frame at a station (clamped to [0, length]).
  StationFrame at(double station_m) const noexcept;
  /// Station where segment `i` starts (i == size() gives the length).
  double segment_start_m(std::size_t i) const noexcept { return starts_m_[i]; }
  const std::vector<Segment>& segments() const noexcept { return segments_; }

 private:
  std::vector<Segment> segments_;
  std::vector<double> starts_m_;         ///< station at each segment's start, plus the end
  std::vector<Eigen::Vector3d> start_points_m_;
  std::vector<double> start_headings_rad_;
  double length_m_ = 0.0;
};

/// Frame built from a unit tangent: left horizontal, up completing a right-handed frame.
StationFrame frame_from_tangent(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& tangent);

}  // namespace edgepose::tunnel_sim
