// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/presets.hpp"

namespace edgepose::tunnel_sim {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kEndClearanceM = 2.0;  // features stop short of the end faces
constexpr double kStretchClearanceM = 0.5;  // and short of a smooth stretch, rings included

Section roadway_section() { return Section::arch(5.0, 4.5, 3.5); }

/// Steel sets, duct, pipe and rough rock along [start, end] of an arched roadway.
void add_features(TunnelConfig& t, StationRange range) {
  t.arches.push_back(SupportArches{range, 1.5, 0.15, 0.12});
  t.ducts.push_back(Duct{range, 1.85, 3.2, 0.4});    // vent duct hung high on the left wall
  t.ducts.push_back(Duct{range, -2.3, 1.0, 0.1});    // compressed-air pipe low on the right
}
}  // namespace

SimConfig features_preset() {
  SimConfig c;
  TunnelConfig& t = c.tunnel;
  constexpr double kGradeRad = 0.01;
  t.segments = {Segment::straight(30.0, kGradeRad), Segment::bend(25.0, 45.0 * kDegToRad, kGradeRad),
                Segment::straight(35.0, kGradeRad), Segment::bend(30.0, -40.0 * kDegToRad, kGradeRad),
                Segment::straight(45.0, kGradeRad)};
  t.section = roadway_section();
  const double length_m = Centreline(t.segments).length_m();
  add_features(t, {kEndClearanceM, length_m - kEndClearanceM});
  t.cross_cuts = {CrossCut{15.0, 1}, CrossCut{70.0, -1}, CrossCut{128.0, 1}};
  t.roughness = Roughness{0.05, 0.8};
  t.closed_ends = true;
  return c;
}

SimConfig featureless_preset() {
  SimConfig c;
  c.tunnel.segments = {Segment::straight(60.0)};
  c.tunnel.section = Section::rectangle(5.0, 4.0);
  c.tunnel.roughness = Roughness{0.0, 0.8};
  c.tunnel.closed_ends = false;
  return c;
}

SimConfig mixed_preset(double featureless_length_m) {
  constexpr double kLeadInM = 5.0;  // features continue this far onto the long straight
  SimConfig c;
  TunnelConfig& t = c.tunnel;
  t.segments = {Segment::straight(30.0), Segment::bend(25.0, 45.0 * kDegToRad),
                Segment::straight(featureless_length_m + 2.0 * kLeadInM), Segment::bend(30.0, -40.0 * kDegToRad),
                Segment::straight(30.0)};
  t.section = roadway_section();
  const Centreline line(t.segments);
  const StationRange smooth{line.segment_start_m(2) + kLeadInM, line.segment_start_m(2) + kLeadInM + featureless_length_m};
  add_features(t, {kEndClearanceM, smooth.start_m - kStretchClearanceM});
  add_features(t, {smooth.end_m + kStretchClearanceM, line.length_m() - kEndClearanceM});
  t.cross_cuts = {CrossCut{15.0, 1}, CrossCut{line.segment_start_m(4) + 15.0, -1}};
  t.roughness = Roughness{0.05, 0.8};
  t.smooth_ranges = {smooth};
  t.closed_ends = true;
  return c;
}

std::optional<SimConfig> preset(std::string_view name) {
  if (name == "features") return features_preset();
  if (name == "featureless") return featureless_preset();
  if (name == "mixed") return mixed_preset();
  return std::nullopt;
}

}  // namespace edgepose::tunnel_sim
