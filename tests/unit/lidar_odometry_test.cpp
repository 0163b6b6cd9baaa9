// SPDX-License-Identifier: Apache-2.0
// LidarOdometry on synthetic scenes with a known motion: which sweeps go into the map, and
// what a weakly seen translation keeps.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <initializer_list>
#include <optional>
#include <random>
#include <vector>

#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"

namespace edgepose::est {
namespace {

// One face of a box from lo to hi, at `at` along `axis`, sampled every 0.1 m (jittered 1 cm).
void add_face(std::vector<Eigen::Vector3d>& pts, std::mt19937& rng, int axis, double at, const Eigen::Vector3d& lo,
              const Eigen::Vector3d& hi) {
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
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
}

// A 12 x 8 x 4 m room with two pillars: every direction constrained, so the registration
// finds the motion and the test can trust it.
std::vector<Eigen::Vector3d> room() {
  std::vector<Eigen::Vector3d> pts;
  std::mt19937 rng(3);
  const Eigen::Vector3d lo(-6, -4, -2), hi(6, 4, 2);
  for (int axis = 0; axis < 3; ++axis) {
    add_face(pts, rng, axis, lo(axis), lo, hi);
    add_face(pts, rng, axis, hi(axis), lo, hi);
  }
  for (const double x : {-2.5, 3.0}) {  // 0.4 m square pillars, floor to ceiling
    const Eigen::Vector3d plo(x - 0.2, 1.0, -2), phi(x + 0.2, 1.4, 2);
    for (int axis = 0; axis < 2; ++axis) {
      add_face(pts, rng, axis, plo(axis), plo, phi);
      add_face(pts, rng, axis, phi(axis), plo, phi);
    }
  }
  return pts;
}

// A 30 x 4 x 4 m gallery, open at both ends (its axis is not seen at all), with no floor or
// roof but 1 m tiles of each starting at `tiles_at`: with the four default ones its height is
// seen, but weakly (a few per cent of the points).
std::vector<Eigen::Vector3d> gallery(std::initializer_list<double> tiles_at = {-9.0, -4.0, 3.0, 8.0}) {
  std::vector<Eigen::Vector3d> pts;
  std::mt19937 rng(5);
  const Eigen::Vector3d lo(-15, -2, -2), hi(15, 2, 2);
  add_face(pts, rng, 1, lo(1), lo, hi);
  add_face(pts, rng, 1, hi(1), lo, hi);
  for (const double x : tiles_at) {
    const Eigen::Vector3d tlo(x, -0.5, -2), thi(x + 1, 0.5, 2);
    add_face(pts, rng, 2, -2, tlo, thi);
    add_face(pts, rng, 2, 2, tlo, thi);
  }
  return pts;
}

struct Drive {
  explicit Drive(const LidarOdometry::Config& config, std::vector<Eigen::Vector3d> seen = room())
      : odometry(config, {131072, 30000}), scene(std::move(seen)) {}
  // The scene seen from `sensor` (world from lidar), 0.1 s after the sweep before.
  LidarOdometry::Result sweep(const Eigen::Isometry3d& sensor,
                              const std::optional<LidarOdometry::Prior>& prior = std::nullopt) {
    points.clear();
    for (const Eigen::Vector3d& p : scene) {
      const Eigen::Vector3f q = (sensor.inverse() * p).cast<float>();
      points.push_back({q.x(), q.y(), q.z(), 0, 0, 0});
    }
    core::PointsView view{points, core::kFieldXyz, {}};
    view.meta.stamp.t_sample_ns = stamp_ns;
    stamp_ns += 100'000'000;
    return odometry.update(view, prior);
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

// Without a prior, once a registration has found a direction it cannot see (here the axis), a
// weakly seen translation that no clear motion has measured keeps the constant-velocity
// guess, and says so: the featureless box's axis and height read 0.001-0.1 on a young map from
// the estimate's own noise, and followed, stepped back (LidarOdometry::gate).
TEST(LidarOdometry, AWeakTranslationNoMotionHasMeasuredKeepsTheGuessAndIsReported) {
  Drive drive(still_sweeps(), gallery());
  drive.sweep(Eigen::Isometry3d::Identity());
  for (int k = 1; k <= 5; ++k) {
    const Eigen::Isometry3d sensor(Eigen::Translation3d(0.0, 0.0, 0.01 * k));  // rising 1 cm a sweep
    const LidarOdometry::Result r = drive.sweep(sensor);
    SCOPED_TRACE(k);
    EXPECT_EQ(r.status, core::PoseStatus::degenerate);
    EXPECT_EQ(r.degenerate_axes & 0b101, 0b101) << "tx (not seen) and tz (held)";
    EXPECT_NEAR(r.T_world_lidar.translation().y(), 0.0, 0.005) << "across is seen: the walls";
    EXPECT_NEAR(r.T_world_lidar.translation().z(), 0.0, 0.002) << "held at the guess (standing still), not followed";
  }
}

// A weak translation the hold lets go (here the height, once floor and roof are seen all
// along) catches up with what it missed while held; that catch-up is no velocity, and where
// the hold takes the direction again it keeps the sensor where the catch-up left it. Kept as
// the next guess, one catch-up in the featureless box was held on and fell back 20 cm.
TEST(LidarOdometry, WhatAWeakTranslationCaughtUpOnceLetGoIsNoVelocity) {
  const std::vector<Eigen::Vector3d> tiled = gallery({-13.0, -11.0, -9.0, -7.0, -5.0, -3.0, -1.0, 1.0, 3.0, 5.0, 7.0, 9.0, 11.0});
  Drive drive(still_sweeps(), tiled);
  drive.sweep(Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d raised(Eigen::Translation3d(0.0, 0.0, 0.05));
  drive.scene = gallery();
  ASSERT_TRUE(drive.sweep(raised).degenerate_axes & 0b100) << "held: the height not yet followed";
  drive.scene = tiled;
  const LidarOdometry::Result let_go = drive.sweep(raised);
  ASSERT_FALSE(let_go.degenerate_axes & 0b100) << "floor and roof all along: the height is seen";
  ASSERT_NEAR(let_go.T_world_lidar.translation().z(), 0.05, 0.005) << "caught up";
  drive.scene = gallery();
  for (int k = 0; k < 3; ++k) {
    const LidarOdometry::Result r = drive.sweep(raised);  // hovering
    SCOPED_TRACE(k);
    EXPECT_TRUE(r.degenerate_axes & 0b100) << "held again";
    EXPECT_NEAR(r.T_world_lidar.translation().z(), 0.05, 0.005) << "where the catch-up left it, not 5 cm a sweep on";
  }
}

// The same flight with a flight controller's motion: the height follows the prior.
TEST(LidarOdometry, AWeakTranslationFollowsAnExternalPrior) {
  Drive drive(still_sweeps(), gallery());
  drive.sweep(Eigen::Isometry3d::Identity());
  const LidarOdometry::Prior step{Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.01))};
  for (int k = 1; k <= 5; ++k) {
    const Eigen::Isometry3d sensor(Eigen::Translation3d(0.0, 0.0, 0.01 * k));
    const LidarOdometry::Result r = drive.sweep(sensor, step);
    SCOPED_TRACE(k);
    EXPECT_LT((r.T_world_lidar.translation() - sensor.translation()).norm(), 0.005);
  }
}

// Where every direction is seen well there is nothing to hold: every sweep is ok.
TEST(LidarOdometry, AWellSeenMotionIsOkFromTheSecondSweep) {
  Drive drive(still_sweeps());
  drive.sweep(Eigen::Isometry3d::Identity());
  for (int k = 1; k <= 5; ++k) {
    const LidarOdometry::Result r = drive.sweep(Eigen::Isometry3d(Eigen::Translation3d(0.1 * k, 0.0, 0.01 * k)));
    SCOPED_TRACE(k);
    EXPECT_EQ(r.status, core::PoseStatus::ok);
    EXPECT_EQ(r.degenerate_axes, 0);
  }
}

}  // namespace
}  // namespace edgepose::est
