// SPDX-License-Identifier: Apache-2.0
// Lidar odometry in fixed memory: after warm-up, an update per sweep allocates nothing, for
// every registration method and both modes.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"
#include "edgepose/tunnel_sim/presets.hpp"
#include "edgepose/tunnel_sim/tunnel_simulator.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

TEST(OdometryAllocations, UpdateIsAllocationFreeAfterWarmup) {
  // Two real outdoor sweeps, alternated: the map keeps changing, so no path stays unexercised.
  const std::vector<core::Point> a = load_cloud(shared_data("lidar_pair_outdoor/251370668.pcd"));
  const std::vector<core::Point> b = load_cloud(shared_data("lidar_pair_outdoor/251371071.pcd"));
  for (auto method : {est::IcpMethod::point_to_plane, est::IcpMethod::point_to_point, est::IcpMethod::ndt, est::IcpMethod::gicp}) {
    for (auto mode : {est::LidarOdometry::Mode::frame_to_map, est::LidarOdometry::Mode::frame_to_frame}) {
      est::LidarOdometry::Config config;
      config.icp.method = method;
      config.mode = mode;
      config.voxel_m = 0.5;
      config.outlier_radius_m = 0.5;
      config.map_every_m = 0;  // every sweep mapped: the mapping path runs each time
      est::LidarOdometry odometry(config, {131072, 200000});
      auto run = [&](int i) {
        core::PointsView view{i % 2 == 0 ? a : b, core::kFieldXyz | core::kFieldIntensity, {}};
        view.meta.stamp.t_sample_ns = std::int64_t{i} * 100'000'000;
        return odometry.update(view);
      };
      for (int i = 0; i < 3; ++i) run(i);
      AllocationScope scope;
      for (int i = 3; i < 9; ++i) ASSERT_GT(run(i).correspondences, 0U);
      EXPECT_EQ(scope.counted().total(), 0U) << est::to_string(method) << (mode == est::LidarOdometry::Mode::frame_to_map ? " map" : " f2f");
    }
  }
}

// The featureless box without a prior: every sweep probes its weak translations
// (constraint_probe.hpp) and holds the axis, and that path allocates nothing either.
TEST(OdometryAllocations, ProbingAFeaturelessBoxIsAllocationFree) {
  const tunnel_sim::TunnelSimulator sim(tunnel_sim::featureless_preset());
  std::vector<std::vector<core::Point>> sweeps(12);
  for (int i = 0; i < 12; ++i) sim.sweep(i, sweeps[static_cast<std::size_t>(i)]);
  est::LidarOdometry odometry(est::LidarOdometry::Config{}, {131072, 30000});
  auto run = [&](int i) {
    core::PointsView view{sweeps[static_cast<std::size_t>(i)], core::kFieldXyz | core::kFieldTime, {}};
    view.meta.stamp.t_sample_ns = std::int64_t{i} * 100'000'000;
    return odometry.update(view);
  };
  for (int i = 0; i < 4; ++i) run(i);
  int probed = 0;
  AllocationScope scope;
  for (int i = 4; i < 12; ++i) probed += run(i).degeneracy.probed_count;
  EXPECT_EQ(scope.counted().total(), 0U);
  EXPECT_GT(probed, 0) << "the probe must have run and held the axis";
}

}  // namespace
}  // namespace edgepose::test
