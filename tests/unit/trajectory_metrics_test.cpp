// SPDX-License-Identifier: Apache-2.0
// Trajectory metrics against hand-computed values.
#include <gtest/gtest.h>

#include "test_files.hpp"
#include "trajectory_metrics.hpp"

namespace edgepose::tools {
namespace {

Trajectory straight_line(int n, double step, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(step * i, 0, 0) + offset;
    t.push_back(T);
  }
  return t;
}

TEST(TrajectoryMetrics, IdenticalTrajectoriesHaveNoError) {
  const Trajectory gt = straight_line(101, 0.1);
  auto e = evaluate_trajectory(gt, gt);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->path_length_m, 10.0, 1e-9);
  EXPECT_NEAR(e->ate_rmse_m, 0, 1e-12);
  EXPECT_NEAR(e->rpe_translation_pct, 0, 1e-9);
}

TEST(TrajectoryMetrics, AConstantOffsetIsRemovedByAlignmentOnly) {
  const Trajectory gt = straight_line(101, 0.1);
  const Trajectory est = straight_line(101, 0.1, Eigen::Vector3d(0, 0.3, 0));
  auto e = evaluate_trajectory(est, gt);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->ate_rmse_m, 0.3, 1e-9);
  EXPECT_NEAR(e->ate_rmse_aligned_m, 0, 1e-9);
  EXPECT_NEAR(e->rpe_translation_pct, 0, 1e-9) << "relative errors ignore a rigid offset";
}

TEST(TrajectoryMetrics, AScaleErrorShowsInRelativeTranslation) {
  const Trajectory gt = straight_line(101, 0.1);
  const Trajectory est = straight_line(101, 0.101);  // 1 % too long
  auto e = evaluate_trajectory(est, gt);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->rpe_translation_pct, 1.0, 0.05);
  EXPECT_NEAR(e->final_drift_m, 0.1, 1e-9);
}

TEST(TrajectoryMetrics, CountsStepsAgainstAndShortOfTheDirectionOfTravel) {
  const Trajectory gt = straight_line(11, 0.1);
  Trajectory est = straight_line(11, 0.1);
  auto e = evaluate_trajectory(est, gt);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->backward_steps, 0U);
  EXPECT_EQ(e->stalled_steps, 0U);
  est[5].translation().x() = 0.35;  // step 4 -> 5 goes 5 cm back (and 5 -> 6 25 cm forward)
  est[8].translation().x() = 0.695; // 0.5 cm back: within the 1 cm tolerance, but a stall
  est[2].translation().x() = 0.14;  // step 1 -> 2 covers 4 of 10 cm: a stall (2 -> 3 covers 16)
  e = evaluate_trajectory(est, gt);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->backward_steps, 1U);
  EXPECT_EQ(e->stalled_steps, 3U);
}

TEST(TrajectoryMetrics, ReadsKittiFilesAndNamesBadLines) {
  const std::string dir = test::scratch_dir("traj");
  test::write_bytes(dir + "/ok.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n");
  auto ok = read_kitti_poses(dir + "/ok.txt");
  ASSERT_TRUE(ok);
  ASSERT_EQ(ok->size(), 2U);
  EXPECT_DOUBLE_EQ((*ok)[1].translation().x(), 1.0);
  test::write_bytes(dir + "/bad.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 x 0 1 0 0 0 0 1 0\n");
  auto bad = read_kitti_poses(dir + "/bad.txt");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message().find("bad.txt:2: value 4 of 12"), std::string_view::npos) << bad.error().message();
  EXPECT_FALSE(evaluate_trajectory(*ok, straight_line(3, 1)));
}

}  // namespace
}  // namespace edgepose::tools
