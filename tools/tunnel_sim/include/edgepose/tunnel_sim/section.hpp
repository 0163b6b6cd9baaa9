// SPDX-License-Identifier: Apache-2.0
/// A roadway cross-section (rectangular or arched) and exact 2D ray exits from it.
#pragma once

#include <Eigen/Core>

namespace edgepose::tunnel_sim {

/// Where a 2D ray leaves a section and the outward wall normal there.
struct SectionExit {
  double t = 0;                                  ///< ray parameter (metres for a unit 3D ray)
  Eigen::Vector2d normal_out = Eigen::Vector2d::Zero();  ///< outward unit normal in (u, v)
};

/// A cross-section in section coordinates: u lateral (left positive), v up from the floor
/// (floor at v = 0, centreline at u = 0). Rectangular: |u| <= width/2, 0 <= v <= height.
/// Arched: straight walls and a circular roof of `roof_radius_m` centred on u = 0 that meets the
/// crown at v = height; radius = width/2 is a semicircle, larger radii a flatter segmental arch.
struct Section {
  enum class Shape { rectangular, arched };

  Shape shape = Shape::rectangular;
  double width_m = 5.0;
  double height_m = 4.0;
  double roof_radius_m = 0.0;  ///< arched only; values below width/2 are raised to width/2

  /// Rectangular section of the given size.
  static Section rectangle(double width_m, double height_m) noexcept;
  /// Arched section; `roof_radius_m` 0 gives a semicircular roof.
  static Section arch(double width_m, double height_m, double roof_radius_m = 0.0) noexcept;

  /// Roof radius actually used (at least width/2).
  double roof_radius() const noexcept;
  /// v of the roof circle's centre (arched only).
  double roof_centre_v() const noexcept;

  /// First t >= t_start at which p + t d lies outside the section grown by `offset_m`
  /// (negative shrinks it), with the normal of the boundary crossed; t = +inf when the ray
  /// never leaves (d parallel to the axis). A start point already outside returns t_start.
  SectionExit exit(const Eigen::Vector2d& p, const Eigen::Vector2d& d, double t_start,
                   double offset_m = 0.0) const noexcept;

  /// Largest of the boundary constraints' distances: negative inside, exactly zero on the
  /// boundary, positive outside (the section equation tests check |value| < tolerance).
  double boundary_value(const Eigen::Vector2d& p) const noexcept;

  /// True when p is inside the section grown by `offset_m`.
  bool contains(const Eigen::Vector2d& p, double offset_m = 0.0) const noexcept;
};

}  // namespace edgepose::tunnel_sim
