// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/lidar_odometry/deskew.hpp"

#include <cmath>

#include "edgepose/est/registration/se3.hpp"

namespace edgepose::est {

void deskew(std::span<Eigen::Vector3d> points, std::span<const float> times_s, const Vector6d& twist_per_s) noexcept {
  if (twist_per_s.isZero(0)) return;
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = se3_exp(static_cast<double>(times_s[i]) * twist_per_s) * points[i];
  }
}

void times_from_azimuth(std::span<const Eigen::Vector3d> points, double period_s, SpinDirection spin,
                        std::span<float> times_s) noexcept {
  if (points.empty()) return;
  constexpr double kTwoPi = 6.283185307179586;
  const double start = std::atan2(points[0].y(), points[0].x());
  const double sign = spin == SpinDirection::clockwise ? -1.0 : 1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double turned = sign * (std::atan2(points[i].y(), points[i].x()) - start);
    turned = std::fmod(turned + 2 * kTwoPi, kTwoPi);
    times_s[i] = static_cast<float>(turned / kTwoPi * period_s);
  }
}

}  // namespace edgepose::est
