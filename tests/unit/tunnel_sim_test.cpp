// SPDX-License-Identifier: Apache-2.0
// Mine-roadway lidar simulator: exact geometry, beam pattern, noise, determinism, KITTI output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "edgepose/tunnel_sim/kitti_sequence.hpp"
#include "edgepose/tunnel_sim/presets.hpp"
#include "edgepose/tunnel_sim/tunnel_simulator.hpp"
#include "test_files.hpp"

namespace edgepose::tunnel_sim {
namespace {

constexpr int kVlp16Rays = 16 * 1800;

/// A hovering, perfectly still flight: the analytic tests need a known sensor pose.
TrajectoryConfig hover_at(double station_m, double height_m) {
  TrajectoryConfig t;
  t.start_station_m = station_m;
  t.height_m = height_m;
  t.mean_speed_m_s = 0.0;
  t.speed_swing_m_s = 0.0;
  t.lateral_sway_m = 0.0;
  t.vertical_sway_m = 0.0;
  t.yaw_wobble_rad = 0.0;
  t.roll_rad = 0.0;
  t.pitch_rad = 0.0;
  return t;
}

void make_exact(LidarModel& lidar) {
  lidar.range_sigma_m = 0.0;
  lidar.dropout_probability = 0.0;
}

/// 400 m straight 5 x 4 m box, lidar hovering on its axis at mid-height, station 200.
SimConfig axis_of_box() {
  SimConfig c;
  c.tunnel.segments = {Segment::straight(400.0)};
  c.tunnel.section = Section::rectangle(5.0, 4.0);
  c.tunnel.closed_ends = false;
  make_exact(c.lidar);
  c.lidar.motion_distortion = false;
  c.lidar.max_range_m = 200.0;  // the +-1 deg beams reach roof and floor at ~115 m
  c.trajectory = hover_at(200.0, 2.0);
  c.T_body_lidar = Eigen::Isometry3d::Identity();
  return c;
}

/// Exact range from (y, z) = (0, 2) to the walls of the 5 x 4 box along a unit direction.
double box_range(const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  if (std::abs(d.y()) > 0.0) t = std::min(t, 2.5 / std::abs(d.y()));
  if (std::abs(d.z()) > 0.0) t = std::min(t, 2.0 / std::abs(d.z()));
  return t;
}

/// Largest |section boundary value| over the points whose station satisfies `keep`.
template <typename Keep>
double worst_section_residual(const TunnelSimulator& sim, int index, const std::vector<core::Point>& pts, Keep keep,
                              int& kept) {
  int hint = -1;
  double worst = 0.0;
  kept = 0;
  for (const core::Point& p : pts) {
    const Eigen::Isometry3d T = sim.T_world_lidar(sim.sweep_start_s(index) + p.t_rel_s);
    const Eigen::Vector3d w = T * Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
    const Eigen::Vector3d suv = sim.geometry().section_coordinates(w, hint);
    if (!keep(suv.x())) continue;
    ++kept;
    worst = std::max(worst, std::abs(sim.config().tunnel.section.boundary_value(suv.tail<2>())));
  }
  return worst;
}

bool same_points(const std::vector<core::Point>& a, const std::vector<core::Point>& b, float tol_m) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i].x_m - b[i].x_m) > tol_m || std::abs(a[i].y_m - b[i].y_m) > tol_m ||
        std::abs(a[i].z_m - b[i].z_m) > tol_m || a[i].ring != b[i].ring || a[i].t_rel_s != b[i].t_rel_s) {
      return false;
    }
  }
  return true;
}

TEST(TunnelSection, ArchedRoofExitLiesOnTheBoundary) {
  const Section s = Section::arch(5.0, 4.5, 3.5);
  for (double angle = 0.05; angle < 3.1; angle += 0.1) {
    const Eigen::Vector2d p(0.3, 1.7);
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    const SectionExit e = s.exit(p, d, 0.0);
    ASSERT_TRUE(std::isfinite(e.t));
    EXPECT_NEAR(s.boundary_value(p + e.t * d), 0.0, 1e-9) << angle;
    EXPECT_TRUE(s.contains(p + 0.999 * e.t * d));
  }
  EXPECT_EQ(s.exit({0.0, 1.0}, {0.0, 0.0}, 0.0).t, std::numeric_limits<double>::infinity());
}

TEST(TunnelSim, RangesOnTheAxisOfABoxMatchTheGeometryExactly) {
  const TunnelSimulator sim(axis_of_box());
  std::vector<core::Point> pts;
  const SweepStats stats = sim.sweep(0, pts);
  ASSERT_EQ(stats.rays, kVlp16Rays);
  ASSERT_EQ(static_cast<int>(pts.size()), kVlp16Rays);
  for (const core::Point& p : pts) {
    const Eigen::Vector3d v(p.x_m, p.y_m, p.z_m);
    const double r = v.norm();
    ASSERT_NEAR(r, box_range(v / r), 1e-4) << v.transpose();
    const double elevation_deg = std::asin(v.z() / r) * 180.0 / 3.14159265358979323846;
    ASSERT_NEAR(elevation_deg, -15.0 + 2.0 * p.ring, 1e-3);
    ASSERT_GE(p.t_rel_s, 0.0F);
    ASSERT_LT(p.t_rel_s, 0.1F);
  }
}

TEST(TunnelSim, DropoutsRemoveTheirShareOfTheSweep) {
  SimConfig c = axis_of_box();
  c.lidar.dropout_probability = 0.1;
  std::vector<core::Point> pts;
  const SweepStats stats = TunnelSimulator(c).sweep(0, pts);
  EXPECT_EQ(stats.returns + stats.dropouts, kVlp16Rays);
  EXPECT_NEAR(stats.dropouts, 0.1 * kVlp16Rays, 4.0 * std::sqrt(kVlp16Rays * 0.09));
}

TEST(TunnelSim, FeaturesSweepHasAlmostEveryVlp16Return) {
  const TunnelSimulator sim(features_preset());
  std::vector<core::Point> pts;
  const SweepStats stats = sim.sweep(300, pts);
  EXPECT_EQ(stats.rays, kVlp16Rays);
  EXPECT_GT(stats.returns, 28000);
  float brightest = 0.0F;
  for (const core::Point& p : pts) {
    ASSERT_GE(p.intensity, 0.0F);
    ASSERT_LE(p.intensity, 255.0F);
    brightest = std::max(brightest, p.intensity);
  }
  EXPECT_GT(brightest, 255.0F * 0.3F);  // only steel and ducts can outshine bare rock
}

TEST(TunnelSim, CrossCutsAndRingsShowUpWhereTheConfigPutsThem) {
  const TunnelGeometry geo(features_preset().tunnel);
  const auto range_left = [&](double station_m) {
    const StationFrame f = geo.centreline().at(station_m);
    int hint = -1;
    RayHit hit;
    EXPECT_TRUE(geo.cast(f.origin_m + 1.5 * f.up, f.left, 100.0, hint, hit));
    return hit;
  };
  EXPECT_NEAR(range_left(15.0).range_m, 8.0, 0.3);   // down the cross-cut to its face
  EXPECT_NEAR(range_left(20.7).range_m, 2.5, 0.3);   // rough rock wall between rings
  const RayHit ring = range_left(20.0);              // sets at 2 + 1.5 k
  EXPECT_EQ(ring.material, Material::steel);
  EXPECT_NEAR(ring.range_m, 2.5 - 0.12, 1e-9);
}

TEST(TunnelSim, FirstGroundTruthIsIdentityAndLaterOnesFollowTheFlight) {
  const TunnelSimulator sim(features_preset());
  EXPECT_TRUE(sim.ground_truth(0).matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12));
  const double travelled_m = sim.ground_truth(10).translation().norm();
  EXPECT_GT(travelled_m, 1.5);  // 1 s at about 2 m/s
  EXPECT_LT(travelled_m, 3.0);
  EXPECT_GT(sim.sweep_count(), 600);
}

TEST(TunnelSim, MotionDistortionChangesPointsOnlyWhenEnabled) {
  SimConfig on = features_preset();
  SimConfig off = on;
  off.lidar.motion_distortion = false;
  std::vector<core::Point> a;
  std::vector<core::Point> b;
  TunnelSimulator(on).sweep(50, a);
  TunnelSimulator(off).sweep(50, b);
  EXPECT_FALSE(same_points(a, b, 0.01F));  // 0.2 m of travel within the sweep

  SimConfig hover_on = axis_of_box();
  hover_on.lidar.motion_distortion = true;
  TunnelSimulator(hover_on).sweep(0, a);
  TunnelSimulator(axis_of_box()).sweep(0, b);
  EXPECT_TRUE(same_points(a, b, 1e-5F));  // no motion, nothing to distort
}

TEST(TunnelSim, SweepsAreDeterministicPerSeedAndIndependentOfOrder) {
  const SimConfig c = mixed_preset();
  const TunnelSimulator first(c);
  const TunnelSimulator second(c);
  std::vector<core::Point> a;
  std::vector<core::Point> b;
  second.sweep(7, b);  // a different sweep first must not change sweep 3
  first.sweep(3, a);
  second.sweep(3, b);
  EXPECT_TRUE(same_points(a, b, 0.0F));

  SimConfig reseeded = c;
  reseeded.lidar.seed += 1;
  TunnelSimulator(reseeded).sweep(3, b);
  EXPECT_FALSE(same_points(a, b, 0.0F));
}

TEST(TunnelSim, FeaturelessRoadwayHasNothingButItsSection) {
  SimConfig c = featureless_preset();
  make_exact(c.lidar);
  const TunnelSimulator sim(c);
  std::vector<core::Point> pts;
  for (const int index : {0, 120, 240}) {
    sim.sweep(index, pts);
    int kept = 0;
    const double worst = worst_section_residual(sim, index, pts, [](double) { return true; }, kept);
    EXPECT_LT(worst, 1e-3) << "sweep " << index;
    EXPECT_GT(kept, 20000);  // open ends: rays leaving the roadway return nothing
  }
}

TEST(TunnelSim, MixedStretchIsSmoothAndFeatureFree) {
  SimConfig c = mixed_preset(40.0);
  make_exact(c.lidar);
  const StationRange smooth = c.tunnel.smooth_ranges.at(0);
  EXPECT_NEAR(smooth.end_m - smooth.start_m, 40.0, 1e-9);
  for (const SupportArches& a : c.tunnel.arches) EXPECT_FALSE(a.range.start_m < smooth.end_m && a.range.end_m > smooth.start_m);
  for (const Duct& d : c.tunnel.ducts) EXPECT_FALSE(d.range.start_m < smooth.end_m && d.range.end_m > smooth.start_m);

  const TunnelSimulator sim(c);
  const int index = sim.sweep_at_station(0.5 * (smooth.start_m + smooth.end_m));
  std::vector<core::Point> pts;
  sim.sweep(index, pts);
  int kept = 0;
  const double worst =
      worst_section_residual(sim, index, pts, [&](double s) { return s > smooth.start_m && s < smooth.end_m; }, kept);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(kept, 20000);
}

TEST(TunnelSim, PresetsByNameAndHdl32Pattern) {
  for (const std::string_view name : kPresetNames) EXPECT_TRUE(preset(name).has_value()) << name;
  EXPECT_FALSE(preset("quarry").has_value());
  const LidarModel hdl = hdl32();
  EXPECT_EQ(hdl.beams.size(), 32U);
  EXPECT_NEAR(hdl.beams.front().elevation_rad * 180.0 / 3.14159265358979323846, -30.67, 1e-9);
  EXPECT_NEAR(hdl.beams.back().elevation_rad * 180.0 / 3.14159265358979323846, 10.67, 1e-9);
  EXPECT_EQ(hdl.columns_per_sweep, 2170);
}

TEST(TunnelSim, KittiSequenceRoundTrip) {
  namespace fs = std::filesystem;
  const std::string dir = test::scratch_dir("tunnel_sim_kitti") + "/seq";
  const SimConfig c = mixed_preset();
  ASSERT_TRUE(write_kitti_sequence(c, dir, 3).has_value());

  const TunnelSimulator sim(c);
  std::vector<core::Point> pts;
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/velodyne/%06d.bin", i);
    const SweepStats stats = sim.sweep(i, pts);
    EXPECT_EQ(fs::file_size(dir + name), static_cast<std::uintmax_t>(stats.returns) * 16U) << name;
  }
  sim.sweep(0, pts);
  const std::string bin = test::read_bytes(dir + "/velodyne/000000.bin");
  float first[4] = {};
  std::memcpy(first, bin.data(), sizeof first);
  EXPECT_EQ(first[0], pts.at(0).x_m);
  EXPECT_EQ(first[1], pts.at(0).y_m);
  EXPECT_EQ(first[2], pts.at(0).z_m);
  EXPECT_EQ(first[3], pts.at(0).intensity);

  std::istringstream poses(test::read_bytes(dir + "/poses.txt"));
  std::string line;
  int lines = 0;
  while (std::getline(poses, line)) {
    std::istringstream row(line);
    const Eigen::Matrix4d expected = sim.ground_truth(lines).matrix();
    for (int k = 0; k < 12; ++k) {
      double value = 0.0;
      ASSERT_TRUE(row >> value) << line;
      EXPECT_NEAR(value, expected(k / 4, k % 4), 1e-8);
    }
    ++lines;
  }
  EXPECT_EQ(lines, 3);
  EXPECT_EQ(test::read_bytes(dir + "/times.txt"), "0.000000e+00\n1.000000e-01\n2.000000e-01\n");
  EXPECT_FALSE(write_kitti_sequence(c, dir, 0).has_value());
}

}  // namespace
}  // namespace edgepose::tunnel_sim
