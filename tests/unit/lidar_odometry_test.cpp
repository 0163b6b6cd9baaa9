// SPDX-License-Identifier: Apache-2.0
// LidarOdometry on a synthetic room with a known motion: which sweeps go into the map.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"

namespace edgepose::est {
namespace {

// A 12 x 8 x 4 m room with two pillars, its surfaces sampled every 0.1 m (jittered): every
// direction constrained, so the registration finds the motion and the test can trust it.
std::vector<Eigen::Vector3d> room() {
  std::vector<Eigen::Vector3d> pts;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  const auto face = [&](int axis, double at, Eigen::Vector3d lo, Eigen::Vector3d hi) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (double a = lo(u); a <= hi(u); a += 0.1) {
      for (double b = lo(v); b <= hi(v); b += 0.1) {
        Eigen::Vector3d p;
        p(axis) = at + jitter(rng);
        p(u) = a + jitter(rng);
        p(v) = b + jitter(rng);
        pts.push_back(p);
      }
    }
  };
  const Eigen::Vector3d lo(-6, -4, -2), hi(6, 4, 2);
  for (int axis = 0; axis < 3; ++axis) {
    face(axis, lo(axis), lo, hi);
    face(axis, hi(axis), lo, hi);
  }
  for (const double x : {-2.5, 3.0}) {  // 0.4 m square pillars, floor to ceiling
    const Eigen::Vector3d plo(x - 0.2, 1.0, -2), phi(x + 0.2, 1.4, 2);
    for (int axis = 0; axis < 2; ++axis) {
      face(axis, plo(axis), plo, phi);
      face(axis, phi(axis), plo, phi);
    }
  }
  return pts;
}

struct Drive {
  explicit Drive(const LidarOdometry::Config& config) : odometry(config, {131072, 30000}), scene(room()) {}
  // The room seen from `sensor` (world from lidar), 0.1 s after the sweep before.
  LidarOdometry::Result sweep(const Eigen::Isometry3d& sensor) {
    points.clear();
    for (const Eigen::Vector3d& p : scene) {
      const Eigen::Vector3f q = (sensor.inverse() * p).cast<float>();
      points.push_back({q.x(), q.y(), q.z(), 0, 0, 0});
    }
    core::PointsView view{points, core::kFieldXyz, {}};
    view.meta.stamp.t_sample_ns = stamp_ns;
    stamp_ns += 100'000'000;
    return odometry.update(view);
  }
  LidarOdometry odometry;
  std::vector<Eigen::Vector3d> scene;
  std::vector<core::Point> points;
  std::int64_t stamp_ns = 0;
};

LidarOdometry::Config still_sweeps() {
  LidarOdometry::Config config;
  config.deskew = false;  // the synthetic sweeps are taken at one instant
  return config;
}

TEST(LidarOdometry, ASweepIsMappedOnceTheSensorHasMovedFarEnoughSinceTheLastMapped) {
  LidarOdometry::Config config = still_sweeps();
  config.map_every_m = 0.4;
  Drive drive(config);
  // 0.15 m per sweep: 0 is mapped, then 0.45 (0.45 m on) and 0.90, none between.
  for (int k = 0; k <= 6; ++k) {
    const Eigen::Isometry3d sensor(Eigen::Translation3d(0.15 * k, 0.0, 0.0));
    const std::uint64_t version = drive.odometry.map().version();
    const LidarOdometry::Result r = drive.sweep(sensor);
    SCOPED_TRACE(k);
    ASSERT_LT((r.T_world_lidar.translation() - sensor.translation()).norm(), 0.02) << "it tracks the motion";
    EXPECT_EQ(r.mapped, k % 3 == 0);
    EXPECT_EQ(drive.odometry.map().version() != version, r.mapped) << "an unmapped sweep leaves the map as it was";
  }
}

TEST(LidarOdometry, ATurnInPlaceIsMappedAndZeroMapsEverySweep) {
  LidarOdometry::Config config = still_sweeps();
  config.map_every_m = 0.4;
  config.map_every_rad = 5.0 * 3.14159265358979 / 180.0;
  Drive turning(config);
  EXPECT_TRUE(turning.sweep(Eigen::Isometry3d::Identity()).mapped);
  EXPECT_FALSE(turning.sweep(Eigen::Isometry3d(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()))).mapped) << "2.9 deg";
  EXPECT_TRUE(turning.sweep(Eigen::Isometry3d(Eigen::AngleAxisd(0.10, Eigen::Vector3d::UnitZ()))).mapped) << "5.7 deg";

  config.map_every_m = 0;
  Drive every(config);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(every.sweep(Eigen::Isometry3d(Eigen::Translation3d(0.05 * k, 0, 0))).mapped);
}

}  // namespace
}  // namespace edgepose::est
