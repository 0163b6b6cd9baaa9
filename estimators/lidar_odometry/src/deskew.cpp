// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/lidar_odometry/deskew.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "edgepose/est/registration/se3.hpp"

namespace edgepose::est {

namespace {
// atan2 within 1.1e-5 rad: Abramowitz & Stegun 4.4.49 on [0, 1] after reducing to one octant.
// A point's time needs a ten-thousandth of a turn (here 2e-6), and libm's atan2 took 7 % of a
// sweep's instructions.
double azimuth(double y, double x) noexcept {
  constexpr double kHalfPi = 1.5707963267948966;
  constexpr double kPi = 3.141592653589793;
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  if (ax == 0 && ay == 0) return 0;
  const bool steep = ay > ax;
  const double t = steep ? ax / ay : ay / ax;
  const double t2 = t * t;
  double a = t * (0.9998660 + t2 * (-0.3302995 + t2 * (0.1801410 + t2 * (-0.0851330 + t2 * 0.0208351))));
  if (steep) a = kHalfPi - a;
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}
}  // namespace

void deskew(std::span<Eigen::Vector3d> points, std::span<const float> times_s, const Vector6d& twist_per_s) noexcept {
  if (twist_per_s.isZero(0) || points.empty()) return;
  constexpr int kIntervals = 64;
  double t_min = times_s[0];
  double t_max = times_s[0];
  for (std::size_t i = 0; i < points.size(); ++i) {
    t_min = std::min(t_min, static_cast<double>(times_s[i]));
    t_max = std::max(t_max, static_cast<double>(times_s[i]));
  }
  const double step = std::max(t_max - t_min, 1e-9) / kIntervals;
  std::array<Eigen::Isometry3d, kIntervals + 1> knots;
  for (int k = 0; k <= kIntervals; ++k) knots[static_cast<std::size_t>(k)] = se3_exp((t_min + k * step) * twist_per_s);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double u = (static_cast<double>(times_s[i]) - t_min) / step;
    const int k = std::clamp(static_cast<int>(u), 0, kIntervals - 1);
    const double f = u - k;
    const Eigen::Vector3d p = points[i];
    points[i] = (1 - f) * (knots[static_cast<std::size_t>(k)] * p) + f * (knots[static_cast<std::size_t>(k) + 1] * p);
  }
}

void times_from_azimuth(std::span<const Eigen::Vector3d> points, double start, double period_s, SpinDirection spin,
                        std::span<float> times_s) noexcept {
  constexpr double kTwoPi = 6.283185307179586;
  const double sign = spin == SpinDirection::clockwise ? -1.0 : 1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // atan2 and start lie in [-pi, pi]: one turn added or taken brings it into [0, 2 pi).
    double turned = sign * (azimuth(points[i].y(), points[i].x()) - start);
    if (turned < 0) turned += kTwoPi;
    if (turned >= kTwoPi) turned -= kTwoPi;
    times_s[i] = static_cast<float>(turned / kTwoPi * period_s);
  }
}

}  // namespace edgepose::est
