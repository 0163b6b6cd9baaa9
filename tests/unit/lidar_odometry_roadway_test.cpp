// SPDX-License-Identifier: Apache-2.0
// LidarOdometry on the simulated roadway (tools/tunnel_sim), in-process: what the CLI tests
// cannot start, a flight that begins where the roadway constrains its axis only weakly.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"
#include "edgepose/tunnel_sim/presets.hpp"
#include "edgepose/tunnel_sim/tunnel_simulator.hpp"

namespace edgepose::est {
namespace {

// The tunnel benchmark's start, 10 m before the mixed roadway's smooth stretch: the axis
// scores 0.015-0.03 there from far steel sets, real, and no direction is degenerate. The
// start-up hold (LidarOdometry::gate) waits for a degenerate direction; in its first form it
// held this axis at zero velocity for the benchmark's whole flight, flagged (docs/lidar-odometry.md).
TEST(LidarOdometryRoadway, AWeakButRealAxisFromTheFirstSweepIsFollowedAndOk) {
  const tunnel_sim::SimConfig config = tunnel_sim::mixed_preset();
  const tunnel_sim::TunnelSimulator sim(config);
  const int first = sim.sweep_at_station(config.tunnel.smooth_ranges.at(0).start_m - 10.0);
  LidarOdometry odometry(LidarOdometry::Config{}, {131072, 30000});
  const Eigen::Isometry3d start = sim.ground_truth(first).inverse();
  std::vector<core::Point> points;
  constexpr int kSweeps = 30;
  for (int i = 0; i < kSweeps; ++i) {
    sim.sweep(first + i, points);
    core::PointsView view{points, core::kFieldXyz | core::kFieldTime, {}};
    view.meta.stamp.t_sample_ns = std::llround((sim.sweep_start_s(first + i) - sim.sweep_start_s(first)) * 1e9);
    const LidarOdometry::Result r = odometry.update(view);
    SCOPED_TRACE(i);
    ASSERT_EQ(r.status, core::PoseStatus::ok);
    if (i + 1 == kSweeps) {
      const Eigen::Isometry3d truth = start * sim.ground_truth(first + i);
      EXPECT_GT(truth.translation().norm(), 5.0) << "the drone flew";
      EXPECT_LT((r.T_world_lidar.translation() - truth.translation()).norm(), 0.1);
    }
  }
}

}  // namespace
}  // namespace edgepose::est
