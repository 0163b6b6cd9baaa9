// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace edgepose::tunnel_sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kParallelEps = 1e-15;

/// First t >= t_start violating a . (p + t d) <= b, the half-plane form of each straight wall.
double half_plane_exit(const Eigen::Vector2d& a, double b, const Eigen::Vector2d& p, const Eigen::Vector2d& d,
                       double t_start) noexcept {
  const double g_start = a.dot(p + t_start * d) - b;
  if (g_start > 0.0) return t_start;
  const double rate = a.dot(d);
  if (rate <= 0.0) return kInf;
  return t_start - g_start / rate;
}
}  // namespace

Section Section::rectangle(double width_m, double height_m) noexcept {
  return Section{Shape::rectangular, width_m, height_m, 0.0};
}

Section Section::arch(double width_m, double height_m, double roof_radius_m) noexcept {
  return Section{Shape::arched, width_m, height_m, roof_radius_m};
}

double Section::roof_radius() const noexcept { return std::max(roof_radius_m, 0.5 * width_m); }

double Section::roof_centre_v() const noexcept { return height_m - roof_radius(); }

SectionExit Section::exit(const Eigen::Vector2d& p, const Eigen::Vector2d& d, double t_start,
                          double offset_m) const noexcept {
  const double half_w = 0.5 * width_m + offset_m;
  SectionExit best{kInf, Eigen::Vector2d::Zero()};
  const auto consider = [&best](double t, const Eigen::Vector2d& n) {
    if (t < best.t) best = SectionExit{t, n};
  };
  consider(half_plane_exit({1.0, 0.0}, half_w, p, d, t_start), {1.0, 0.0});
  consider(half_plane_exit({-1.0, 0.0}, half_w, p, d, t_start), {-1.0, 0.0});
  consider(half_plane_exit({0.0, -1.0}, offset_m, p, d, t_start), {0.0, -1.0});
  if (shape == Shape::rectangular) {
    consider(half_plane_exit({0.0, 1.0}, height_m + offset_m, p, d, t_start), {0.0, 1.0});
    return best;
  }

  // Roof: the allowed set is {v <= c} union disc(centre (0, c), R + offset). It is violated on
  // A ∩ B with A = {t >= t_start : v(t) > c} and B = outside the disc; take the earliest such t.
  const double c = roof_centre_v();
  const double r = roof_radius() + offset_m;
  double a0 = t_start;
  double a1 = kInf;
  const double v_start = p.y() + t_start * d.y();
  if (std::abs(d.y()) < kParallelEps) {
    if (v_start <= c) return best;
  } else if (d.y() > 0.0) {
    a0 = std::max(t_start, (c - p.y()) / d.y());
  } else {
    if (v_start <= c) return best;
    a1 = (c - p.y()) / d.y();
  }
  const Eigen::Vector2d q = p - Eigen::Vector2d(0.0, c);
  const double qa = d.squaredNorm();
  const double qb = q.dot(d);
  const double qc = q.squaredNorm() - r * r;
  const double disc = qb * qb - qa * qc;
  double t_roof = kInf;
  if (qa < kParallelEps || disc <= 0.0) {
    // Never crosses the circle: outside everywhere or nowhere along the ray.
    if (qc > 0.0 || (qa >= kParallelEps && disc <= 0.0)) t_roof = a0;
  } else {
    const double root = std::sqrt(disc);
    const double t1 = (-qb - root) / qa;
    const double t2 = (-qb + root) / qa;
    if (a0 < t1) {
      t_roof = a0;
    } else if (std::max(a0, t2) <= a1) {
      t_roof = std::max(a0, t2);
    }
  }
  if (t_roof <= a1 && t_roof < best.t) {
    const Eigen::Vector2d hit = q + t_roof * d;
    const double n = hit.norm();
    consider(t_roof, n > 0.0 ? Eigen::Vector2d(hit / n) : Eigen::Vector2d(0.0, 1.0));
  }
  return best;
}

double Section::boundary_value(const Eigen::Vector2d& p) const noexcept {
  double value = std::max({p.x() - 0.5 * width_m, -p.x() - 0.5 * width_m, -p.y()});
  if (shape == Shape::rectangular) return std::max(value, p.y() - height_m);
  const double c = roof_centre_v();
  if (p.y() > c) value = std::max(value, (p - Eigen::Vector2d(0.0, c)).norm() - roof_radius());
  return value;
}

bool Section::contains(const Eigen::Vector2d& p, double offset_m) const noexcept {
  const double half_w = 0.5 * width_m + offset_m;
  if (std::abs(p.x()) > half_w || p.y() < -offset_m) return false;
  if (shape == Shape::rectangular) return p.y() <= height_m + offset_m;
  const double c = roof_centre_v();
  return p.y() <= c || (p - Eigen::Vector2d(0.0, c)).norm() <= roof_radius() + offset_m;
}

}  // namespace edgepose::tunnel_sim
