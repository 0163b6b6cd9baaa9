// SPDX-License-Identifier: Apache-2.0
/// Parameters of a simulated mine roadway: centreline, section and features.
#pragma once

#include <cstdint>
#include <vector>

#include "edgepose/tunnel_sim/centreline.hpp"
#include "edgepose/tunnel_sim/section.hpp"

namespace edgepose::tunnel_sim {

/// A closed station interval [start_m, end_m] along the centreline.
struct StationRange {
  double start_m = 0.0;
  double end_m = 0.0;

  bool contains(double s_m) const noexcept { return s_m >= start_m && s_m <= end_m; }
};

/// Steel support sets: rings hugging the section every `spacing_m` over a station range.
/// Rings are skipped where a cross-cut opens (the opening is framed differently in practice).
struct SupportArches {
  StationRange range{0.0, 0.0};
  double spacing_m = 1.5;
  double width_m = 0.15;   ///< flange width along the roadway
  double depth_m = 0.12;   ///< how far the ring stands proud of the wall, inwards
};

/// A straight cylinder (vent duct, air or water pipe) running along the roadway.
struct Duct {
  StationRange range{0.0, 0.0};
  double u_m = 0.0;       ///< centre, section coordinates (left positive)
  double v_m = 0.0;       ///< centre height above the floor
  double radius_m = 0.3;
};

/// A side tunnel leaving the roadway square to it at `station_m`, ending in a face after
/// `length_m` (measured from the main centreline).
struct CrossCut {
  double station_m = 0.0;
  int side = 1;           ///< +1 to the left, -1 to the right
  double length_m = 8.0;
  Section section = Section::arch(4.0, 3.8, 3.0);
};

/// Rough rock: the wall is pushed in or out along its normal by amplitude * noise.
struct Roughness {
  double amplitude_m = 0.0;  ///< peak displacement; 0 gives smooth walls
  double cell_m = 0.8;       ///< coarse wavelength of the bumps
};

/// Everything that defines a roadway. Cross-cuts must sit on straight segments.
struct TunnelConfig {
  std::vector<Segment> segments{Segment::straight(60.0)};
  Section section = Section::rectangle(5.0, 4.0);
  std::vector<SupportArches> arches;
  std::vector<Duct> ducts;
  std::vector<CrossCut> cross_cuts;
  Roughness roughness;
  /// Stretches forced smooth (roughness faded out over `smooth_ramp_m` at their ends).
  std::vector<StationRange> smooth_ranges;
  double smooth_ramp_m = 1.0;
  /// true: rock faces close both ends; false: rays leaving an end get no return, so an
  /// open straight shows no along-axis structure at all.
  bool closed_ends = true;
  double bend_chord_m = 0.5;  ///< bends become mitred straight chords at most this long
  std::uint64_t seed = 1;     ///< picks the roughness field
};

}  // namespace edgepose::tunnel_sim
