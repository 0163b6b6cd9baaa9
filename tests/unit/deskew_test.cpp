// SPDX-License-Identifier: Apache-2.0
// Deskew against the exact per-point exponential, and point times from the azimuth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "edgepose/est/lidar_odometry/deskew.hpp"
#include "edgepose/est/registration/se3.hpp"

namespace edgepose::est {
namespace {

TEST(Deskew, MatchesTheExactExponentialAtEveryPoint) {
  // A brisk drone: 5 m/s, 2 rad/s about a tilted axis; points out to 40 m over one 0.1 s sweep.
  Vector6d twist;
  twist << 5.0, -1.0, 0.5, 0.4, -0.6, 1.8;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-40, 40);
  std::uniform_real_distribution<float> time(0.0f, 0.1f);
  std::vector<Eigen::Vector3d> points;
  std::vector<float> times;
  for (int i = 0; i < 2000; ++i) {
    points.emplace_back(coord(rng), coord(rng), coord(rng) / 4);
    times.push_back(time(rng));
  }
  std::vector<Eigen::Vector3d> moved = points;
  deskew(moved, times, twist);
  double worst = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d exact = se3_exp(static_cast<double>(times[i]) * twist) * points[i];
    worst = std::max(worst, (moved[i] - exact).norm());
  }
  EXPECT_LT(worst, 1e-4) << "interpolation between knots";
  EXPECT_GT((moved[0] - points[0]).norm(), 0.01) << "the points did move";
}

TEST(Deskew, AZeroTwistLeavesThePointsAlone) {
  std::vector<Eigen::Vector3d> points{{1, 2, 3}, {-4, 5, 0.5}};
  const std::vector<float> times{0.0f, 0.05f};
  const auto before = points;
  deskew(points, times, Vector6d::Zero());
  EXPECT_EQ(points, before);
}

TEST(TimesFromAzimuth, AClockwiseQuarterTurnIsAQuarterOfTheSweep) {
  // Seen from above a clockwise spin goes from +x to -y: a quarter of 0.1 s later.
  const std::vector<Eigen::Vector3d> points{{10, 0, 0}, {0, -10, 1}, {-10, 0, 0}, {0, 10, 0}};
  std::vector<float> times(points.size());
  times_from_azimuth(points, 0.0, 0.1, SpinDirection::clockwise, times);
  EXPECT_NEAR(times[0], 0.0, 1e-6);
  EXPECT_NEAR(times[1], 0.025, 1e-6);
  EXPECT_NEAR(times[2], 0.05, 1e-6);
  EXPECT_NEAR(times[3], 0.075, 1e-6);
  times_from_azimuth(points, 0.0, 0.1, SpinDirection::counter_clockwise, times);
  EXPECT_NEAR(times[3], 0.025, 1e-6);
}

// The azimuth is a polynomial atan2: within 2e-6 of the sweep of libm's in every octant and
// on the axes and diagonals, where the octant reduction switches.
TEST(TimesFromAzimuth, MatchesTheExactAzimuthAllRound) {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 3600; ++k) {
    const double a = -3.14159265358979 + k * 6.28318530717959 / 3600;
    points.emplace_back(7 * std::cos(a), 7 * std::sin(a), 0.3);
  }
  for (const double x : {-1.0, 0.0, 1.0}) {
    for (const double y : {-1.0, 0.0, 1.0}) points.emplace_back(x, y, 0);
  }
  const double start = 0.4;
  std::vector<float> times(points.size());
  times_from_azimuth(points, start, 1.0, SpinDirection::counter_clockwise, times);
  for (std::size_t i = 0; i < points.size(); ++i) {
    double turned = std::atan2(points[i].y(), points[i].x()) - start;
    if (turned < 0) turned += 6.283185307179586;
    const double exact = turned / 6.283185307179586;
    // A point at the start azimuth may land on either end of the sweep.
    const double error = std::min(std::abs(times[i] - exact), 1.0 - std::abs(times[i] - exact));
    EXPECT_LT(error, 2e-6) << "point " << i << " at " << points[i].transpose();
  }
}

}  // namespace
}  // namespace edgepose::est
