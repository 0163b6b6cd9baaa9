// SPDX-License-Identifier: Apache-2.0
/// The roadway as ray-castable geometry: mitred straight prisms along the centreline plus
/// analytic primitives for support rings, ducts and cross-cuts.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "edgepose/tunnel_sim/centreline.hpp"
#include "edgepose/tunnel_sim/tunnel_config.hpp"
#include "edgepose/tunnel_sim/value_noise.hpp"

namespace edgepose::tunnel_sim {

/// What a ray struck; drives the simulated intensity.
enum class Material : std::uint8_t { rock, steel, duct };

/// The first surface along a ray.
struct RayHit {
  double range_m = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, world, on the side the ray came from
  Material material = Material::rock;
  double station_m = 0.0;  ///< roadway station of the hit (cross-cuts: their junction station)
};

/// Why this structure: a lidar ray in a roadway mostly flies along the axis, so walking the
/// centreline's pieces (each a prism with an exact 2D section exit) costs one piece on a
/// straight and a few chords in a bend, independent of tunnel length, with no mesh or grid to
/// build. Rings are slabs of the section's shell (sorted by station, the first one the ray
/// enters wins), ducts are circles in the section plane, and a cross-cut is a second prism
/// that takes over when the main-wall hit lies in its opening. Roughness moves a rock hit along
/// the ray by the wall displacement over the incidence cosine (first order, two fixed-point
/// steps), which is exact for smooth walls and accurate for bumps of a few centimetres.
class TunnelGeometry {
 public:
  explicit TunnelGeometry(const TunnelConfig& config);

  /// Casts the unit ray `dir` from `origin_m`. Returns false when nothing is hit within
  /// `max_range_m`. `piece_hint` carries the piece holding the origin between calls (start
  /// with -1); consecutive rays from nearby origins then locate in O(1).
  bool cast(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& dir, double max_range_m, int& piece_hint,
            RayHit& hit) const noexcept;

  /// (station, u, v) of a world point in the section frame of the piece holding it.
  Eigen::Vector3d section_coordinates(const Eigen::Vector3d& p_m, int& piece_hint) const noexcept;

  /// Roughness weight at a station: 1 on rough rock, 0 inside the smooth ranges.
  double roughness_weight(double station_m) const noexcept;

  const Centreline& centreline() const noexcept { return centreline_; }
  const TunnelConfig& config() const noexcept { return config_; }
  std::size_t piece_count() const noexcept { return pieces_.size(); }
  std::size_t ring_count() const noexcept { return rings_.size(); }

 private:
  struct Piece {
    Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< floor centre at the piece's start
    Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();
    Eigen::Vector3d left = Eigen::Vector3d::UnitY();
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d start_normal = Eigen::Vector3d::UnitX();  ///< mitre plane through origin_m
    Eigen::Vector3d end_point_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d end_normal = Eigen::Vector3d::UnitX();    ///< mitre plane through end_point_m
    double station_m = 0.0;
    double station_per_m = 1.0;      ///< plan station per metre of chord
    std::size_t first_ring = 0;      ///< rings_[first_ring, last_ring) start in this piece
    std::size_t last_ring = 0;
  };
  struct Ring {
    double station_m = 0.0;
    double width_m = 0.0;
    double depth_m = 0.0;
  };
  struct CrossCutFrame {
    Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitY();     ///< into the cross-cut
    Eigen::Vector3d lateral = Eigen::Vector3d::UnitX();  ///< its section's u (main tangent)
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    double length_m = 0.0;
    double station_m = 0.0;
    Section section;
  };

  int locate(const Eigen::Vector3d& p_m, int hint) const noexcept;
  bool cast_cross_cut(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& dir, double max_range_m,
                      RayHit& hit) const noexcept;
  void roughen(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& dir, RayHit& hit) const noexcept;

  TunnelConfig config_;
  Centreline centreline_;
  ValueNoise noise_;
  std::vector<Piece> pieces_;
  std::vector<Ring> rings_;
  std::vector<CrossCutFrame> cross_cuts_;
};

}  // namespace edgepose::tunnel_sim
