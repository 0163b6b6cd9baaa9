// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/tunnel_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace edgepose::tunnel_sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStraightTurnRad = 1e-12;
constexpr double kAxialEps = 1e-12;
/// Grazing rays would move by amplitude / cos -> huge; real bumps occlude first, so cap it.
constexpr double kMinRoughCos = 0.3;
/// Opening test margin, so a hit exactly on the opening's edge stays on the main wall.
constexpr double kOpeningEdgeM = 1e-6;

Eigen::Vector3d to_world(const Eigen::Vector2d& n_uv, const Eigen::Vector3d& u_axis, const Eigen::Vector3d& v_axis) {
  return n_uv.x() * u_axis + n_uv.y() * v_axis;
}
}  // namespace

TunnelGeometry::TunnelGeometry(const TunnelConfig& config)
    : config_(config), centreline_(config.segments), noise_(config.roughness.cell_m, config.seed) {
  // Chord vertices: segment ends, plus even subdivisions of each bend.
  std::vector<double> stations{0.0};
  for (std::size_t i = 0; i < centreline_.segments().size(); ++i) {
    const Segment& seg = centreline_.segments()[i];
    const double s0 = centreline_.segment_start_m(i);
    std::size_t chords = 1;
    if (std::abs(seg.turn_rad) > kStraightTurnRad && config_.bend_chord_m > 0.0) {
      chords = static_cast<std::size_t>(std::ceil(seg.length_m / config_.bend_chord_m));
    }
    for (std::size_t c = 1; c <= chords; ++c) {
      stations.push_back(s0 + seg.length_m * static_cast<double>(c) / static_cast<double>(chords));
    }
  }
  std::vector<Eigen::Vector3d> vertices;
  for (const double s : stations) vertices.push_back(centreline_.at(s).origin_m);
  for (std::size_t j = 0; j + 1 < vertices.size(); ++j) {
    const Eigen::Vector3d chord = vertices[j + 1] - vertices[j];
    const StationFrame f = frame_from_tangent(vertices[j], chord);
    Piece p;
    p.origin_m = vertices[j];
    p.tangent = f.tangent;
    p.left = f.left;
    p.up = f.up;
    p.end_point_m = vertices[j + 1];
    p.station_m = stations[j];
    p.station_per_m = (stations[j + 1] - stations[j]) / chord.norm();
    pieces_.push_back(p);
  }
  // Mitre planes bisect neighbouring chords, so prisms of one section meet without gaps.
  for (std::size_t j = 0; j < pieces_.size(); ++j) {
    pieces_[j].start_normal =
        j == 0 ? pieces_[j].tangent : Eigen::Vector3d((pieces_[j - 1].tangent + pieces_[j].tangent).normalized());
    pieces_[j].end_normal = j + 1 == pieces_.size()
                                ? pieces_[j].tangent
                                : Eigen::Vector3d((pieces_[j].tangent + pieces_[j + 1].tangent).normalized());
  }

  for (const CrossCut& cc : config_.cross_cuts) {
    const StationFrame f = centreline_.at(cc.station_m);
    cross_cuts_.push_back(CrossCutFrame{f.origin_m, (cc.side >= 0 ? 1.0 : -1.0) * f.left, f.tangent, f.up,
                                        cc.length_m, cc.station_m, cc.section});
  }
  for (const SupportArches& set : config_.arches) {
    if (set.spacing_m <= 0.0) continue;
    for (double s = set.range.start_m; s <= set.range.end_m; s += set.spacing_m) {
      const bool in_opening = std::any_of(config_.cross_cuts.begin(), config_.cross_cuts.end(), [&](const CrossCut& cc) {
        return std::abs(s - cc.station_m) < 0.5 * (cc.section.width_m + set.width_m);
      });
      if (!in_opening) rings_.push_back(Ring{s, set.width_m, set.depth_m});
    }
  }
  std::sort(rings_.begin(), rings_.end(), [](const Ring& a, const Ring& b) { return a.station_m < b.station_m; });
  std::size_t r = 0;
  for (std::size_t j = 0; j < pieces_.size(); ++j) {
    const double end_s = j + 1 < pieces_.size() ? pieces_[j + 1].station_m : kInf;
    pieces_[j].first_ring = r;
    while (r < rings_.size() && rings_[r].station_m < end_s) ++r;
    pieces_[j].last_ring = r;
  }
}

int TunnelGeometry::locate(const Eigen::Vector3d& p_m, int hint) const noexcept {
  const int n = static_cast<int>(pieces_.size());
  int k = std::clamp(hint, 0, n - 1);
  // Walk towards the piece whose mitre planes bracket the point; at most one pass.
  for (int step = 0; step < n; ++step) {
    const Piece& piece = pieces_[k];
    if (k > 0 && (p_m - piece.origin_m).dot(piece.start_normal) < 0.0) {
      --k;
    } else if (k + 1 < n && (p_m - piece.end_point_m).dot(piece.end_normal) >= 0.0) {
      ++k;
    } else {
      break;
    }
  }
  return k;
}

bool TunnelGeometry::cast(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& dir, double max_range_m,
                          int& piece_hint, RayHit& hit) const noexcept {
  if (pieces_.empty()) return false;
  const int n = static_cast<int>(pieces_.size());
  int k = locate(origin_m, piece_hint);
  piece_hint = k;
  const Section& section = config_.section;
  double t_enter = 0.0;
  for (int guard = 0; guard < 2 * n + 2; ++guard) {
    const Piece& piece = pieces_[k];
    double t_leave = kInf;
    int next = k;
    const double den_end = dir.dot(piece.end_normal);
    if (den_end > 0.0) {
      t_leave = std::max(t_enter, (piece.end_point_m - origin_m).dot(piece.end_normal) / den_end);
      next = k + 1;
    }
    const double den_start = dir.dot(piece.start_normal);
    if (den_start < 0.0) {
      const double t = std::max(t_enter, (piece.origin_m - origin_m).dot(piece.start_normal) / den_start);
      if (t < t_leave) {
        t_leave = t;
        next = k - 1;
      }
    }

    const Eigen::Vector3d rel = origin_m - piece.origin_m;
    const double oa = rel.dot(piece.tangent);
    const double da = dir.dot(piece.tangent);
    const Eigen::Vector2d puv(rel.dot(piece.left), rel.dot(piece.up));
    const Eigen::Vector2d duv(dir.dot(piece.left), dir.dot(piece.up));
    double t_best = std::min(t_leave, max_range_m);
    bool found = false;

    const SectionExit wall = section.exit(puv, duv, t_enter);
    if (wall.t <= t_best) {
      t_best = wall.t;
      hit.normal = -to_world(wall.normal_out, piece.left, piece.up);
      hit.material = Material::rock;
      found = true;
    }

    const double piece_end_s = k + 1 < n ? pieces_[k + 1].station_m : centreline_.length_m();
    for (const Duct& duct : config_.ducts) {
      if (duct.range.end_m < piece.station_m || duct.range.start_m > piece_end_s) continue;
      const Eigen::Vector2d q = puv - Eigen::Vector2d(duct.u_m, duct.v_m);
      const double qa = duv.squaredNorm();
      const double qb = q.dot(duv);
      const double disc = qb * qb - qa * (q.squaredNorm() - duct.radius_m * duct.radius_m);
      if (qa < kAxialEps || disc <= 0.0) continue;
      const double t = (-qb - std::sqrt(disc)) / qa;
      if (t < t_enter || t >= t_best) continue;
      const double s = piece.station_m + (oa + t * da) * piece.station_per_m;
      if (!duct.range.contains(s)) continue;
      t_best = t;
      hit.normal = to_world((q + t * duv).normalized(), piece.left, piece.up);
      hit.material = Material::duct;
      found = true;
    }

    // Rings are disjoint slabs along the chord; visiting them in the ray's axial direction
    // makes the first ring hit the nearest.
    const std::size_t ring_count_here = piece.last_ring - piece.first_ring;
    for (std::size_t i = 0; i < ring_count_here; ++i) {
      const Ring& ring = rings_[da >= 0.0 ? piece.first_ring + i : piece.last_ring - 1 - i];
      const double a_mid = (ring.station_m - piece.station_m) / piece.station_per_m;
      const double lo = a_mid - 0.5 * ring.width_m;
      const double hi = a_mid + 0.5 * ring.width_m;
      double ts0 = t_enter;
      double ts1 = kInf;
      if (std::abs(da) < kAxialEps) {
        if (oa < lo || oa > hi) continue;
      } else {
        ts0 = (lo - oa) / da;
        ts1 = (hi - oa) / da;
        if (ts0 > ts1) std::swap(ts0, ts1);
        ts0 = std::max(ts0, t_enter);
        if (ts1 < ts0) continue;
        if (ts0 >= t_best) break;
      }
      const SectionExit shell = section.exit(puv, duv, ts0, -ring.depth_m);
      if (shell.t <= ts1 && shell.t < t_best) {
        t_best = shell.t;
        hit.normal = shell.t == ts0 && std::abs(da) >= kAxialEps ? Eigen::Vector3d((da > 0.0 ? -1.0 : 1.0) * piece.tangent)
                                                                 : Eigen::Vector3d(-to_world(shell.normal_out, piece.left, piece.up));
        hit.material = Material::steel;
        found = true;
        break;
      }
    }

    if (found) {
      hit.range_m = t_best;
      hit.station_m = piece.station_m + (oa + t_best * da) * piece.station_per_m;
      if (hit.material == Material::rock && !cross_cuts_.empty() && !cast_cross_cut(origin_m, dir, max_range_m, hit)) {
        return false;
      }
      if (hit.material == Material::rock) roughen(origin_m, dir, hit);
      return hit.range_m <= max_range_m;
    }
    if (t_leave >= max_range_m) return false;
    if (next < 0 || next >= n) {
      if (!config_.closed_ends) return false;
      hit.range_m = t_leave;
      hit.normal = next < 0 ? piece.start_normal : Eigen::Vector3d(-piece.end_normal);
      hit.material = Material::rock;
      hit.station_m = next < 0 ? 0.0 : centreline_.length_m();
      roughen(origin_m, dir, hit);
      return hit.range_m <= max_range_m;
    }
    k = next;
    t_enter = t_leave;
  }
  return false;
}

bool TunnelGeometry::cast_cross_cut(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& dir, double max_range_m,
                                    RayHit& hit) const noexcept {
  const Eigen::Vector3d p = origin_m + hit.range_m * dir;
  for (const CrossCutFrame& cc : cross_cuts_) {
    const Eigen::Vector3d rel = p - cc.origin_m;
    const double a = rel.dot(cc.axis);
    if (a <= 0.0 || a >= cc.length_m) continue;
    if (!cc.section.contains({rel.dot(cc.lateral), rel.dot(cc.up)}, -kOpeningEdgeM)) continue;
    // The hit lies in this opening: the ray carries on inside the cross-cut's own prism.
    const Eigen::Vector3d o_rel = origin_m - cc.origin_m;
    const SectionExit wall = cc.section.exit({o_rel.dot(cc.lateral), o_rel.dot(cc.up)},
                                             {dir.dot(cc.lateral), dir.dot(cc.up)}, hit.range_m);
    const double da = dir.dot(cc.axis);
    const double t_face = da > 0.0 ? (cc.length_m - o_rel.dot(cc.axis)) / da : kInf;
    if (std::min(wall.t, t_face) > max_range_m) return false;
    if (t_face < wall.t) {
      hit.range_m = t_face;
      hit.normal = -cc.axis;
    } else {
      hit.range_m = wall.t;
      hit.normal = -to_world(wall.normal_out, cc.lateral, cc.up);
    }
    hit.station_m = cc.station_m;
    return true;
  }
  return true;
}

void TunnelGeometry::roughen(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& dir, RayHit& hit) const noexcept {
  const double amplitude = config_.roughness.amplitude_m * roughness_weight(hit.station_m);
  if (amplitude <= 0.0) return;
  // A wall pushed inwards by h along its normal is met h / cos earlier (first order in h/R).
  const double inv_cos = 1.0 / std::max(std::abs(dir.dot(hit.normal)), kMinRoughCos);
  const double t0 = hit.range_m;
  double t = t0;
  for (int iter = 0; iter < 2; ++iter) t = t0 - amplitude * noise_.at(origin_m + t * dir) * inv_cos;
  hit.range_m = std::max(t, 0.0);
}

double TunnelGeometry::roughness_weight(double station_m) const noexcept {
  double w = 1.0;
  for (const StationRange& r : config_.smooth_ranges) {
    if (r.contains(station_m)) return 0.0;
    const double outside_m = station_m < r.start_m ? r.start_m - station_m : station_m - r.end_m;
    w = std::min(w, config_.smooth_ramp_m > 0.0 ? std::clamp(outside_m / config_.smooth_ramp_m, 0.0, 1.0) : 1.0);
  }
  return w;
}

Eigen::Vector3d TunnelGeometry::section_coordinates(const Eigen::Vector3d& p_m, int& piece_hint) const noexcept {
  if (pieces_.empty()) return Eigen::Vector3d::Zero();
  piece_hint = locate(p_m, piece_hint);
  const Piece& piece = pieces_[piece_hint];
  const Eigen::Vector3d rel = p_m - piece.origin_m;
  return {piece.station_m + rel.dot(piece.tangent) * piece.station_per_m, rel.dot(piece.left), rel.dot(piece.up)};
}

}  // namespace edgepose::tunnel_sim
