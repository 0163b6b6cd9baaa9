// SPDX-License-Identifier: Apache-2.0
// The model-based block pose on the simulated cell (tools/binpick_sim: ray-cast block with wood
// grain, directional light and shadow, defocus, noise, blocks resting tilted on stacks): per-axis
// RMSE in the stage frame against the renderer's exact labels (modulo the 180-degree turn), pick
// success (2 mm, 1 deg), ms per image at 1920 x 1374 on one thread, and the empty bin.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/binpick_sim/block_renderer.hpp"
#include "edgepose/binpick_sim/cell_model.hpp"
#include "edgepose/binpick_sim/pose_sampler.hpp"
#include "edgepose/est/bin_picking/block_pose.hpp"
#include "edgepose/est/bin_picking/block_pose_frames.hpp"

namespace bp = edgepose::est::binpick;
namespace sim = edgepose::binpick_sim;

namespace edgepose::test {
namespace {

// CPU time of this thread (ms): the one-core cost of a call, whatever else shares the machine.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

cv::Mat to_bgr(const sim::RgbImage& img) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

est::planar_target::CameraIntrinsics intrinsics(const sim::CameraModel& c) {
  est::planar_target::CameraIntrinsics cam;
  cam.K = cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cam.distortion = (cv::Mat_<double>(1, 5) << c.k1, c.k2, 0.0, 0.0, 0.0);
  cam.width = c.width;
  cam.height = c.height;
  return cam;
}

// Stage-from-camera in m: the inverse of the cell's T_cam_stage (mm).
Eigen::Matrix4d stage_from_camera_m(double camera_height_mm) {
  Eigen::Matrix4d T = sim::camera_from_stage(camera_height_mm).inverse().matrix();
  T.block<3, 1>(0, 3) /= 1000.0;
  return T;
}

TEST(BinpickPnpCell, RenderedCellMeetsTheIssueTargets) {
  sim::SceneConfig scene;  // docs/binpick-sim.md defaults: camera 500 mm over the floor, straight down
  const sim::BlockRenderer renderer(scene);
  sim::PoseRanges ranges;  // tilts up to 4 deg, stacks of 0..2 blocks
  constexpr std::size_t kImages = 24;
  const std::vector<sim::BlockPose> poses = sim::sample_poses(scene, ranges, kImages, 2026);
  const Eigen::Matrix4d T_stage_cam = stage_from_camera_m(scene.camera_height_mm);

  bp::BlockPoseConfig cfg;
  cfg.floor_up_cam = T_stage_cam.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d::UnitZ();
  // Default tilt_prior_sigma_deg (0): blocks rest tilted on others here (block_pose.hpp).
  bp::BlockPoseEstimator est(cfg, intrinsics(scene.camera));
  cv::setNumThreads(1);

  double se[6] = {0, 0, 0, 0, 0, 0};
  int found = 0, success = 0;
  double ms_sum = 0, ms_max = 0, cpu_sum = 0;
  for (std::size_t i = 0; i < kImages; ++i) {
    const cv::Mat bgr = to_bgr(renderer.render(&poses[i], 100 + i));
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    auto r = est.locate(bgr);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    cpu_sum += thread_cpu_ms() - c0;
    ms_sum += ms;
    ms_max = std::max(ms_max, ms);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    if (!r->found) {
      ADD_FAILURE() << "image " << i << ": not found (" << bp::to_string(r->miss) << ")";
      continue;
    }
    ++found;
    // Stage frame numbers, the renderer's labels being the truth (both canonical modulo 180 deg U).
    const auto n = bp::to_xyzuvw_mm_deg(bp::to_base_frame(*r, T_stage_cam).T_parent_block);
    const sim::BlockPose& t = poses[i];
    double du = n[3] - t.u_deg;
    while (du > 90.0) du -= 180.0;
    while (du <= -90.0) du += 180.0;
    // Under the half turn V and W change sign with U (cell_model.hpp, canonical_pose).
    const bool turned = std::abs(n[3] - t.u_deg - du) > 90.0;
    const double dv = (turned ? -n[4] : n[4]) - t.v_deg;
    const double dw = (turned ? -n[5] : n[5]) - t.w_deg;
    const double d[6] = {n[0] - t.x_mm, n[1] - t.y_mm, n[2] - t.z_mm, du, dv, dw};
    for (int a = 0; a < 6; ++a) se[a] += d[a] * d[a];
    const double dpos = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (dpos <= 2.0 && std::abs(du) <= 1.0) ++success;
    if (dpos > 2.0 || std::abs(du) > 1.0) {
      std::printf("  image %zu: d %.2f %.2f %.2f mm, %.2f %.2f %.2f deg (truth X %.1f Y %.1f Z %.1f U %.1f V %.1f W %.1f)\n", i,
                  d[0], d[1], d[2], d[3], d[4], d[5], t.x_mm, t.y_mm, t.z_mm, t.u_deg, t.v_deg, t.w_deg);
    }
  }
  auto rmse = [&](int a) { return std::sqrt(se[a] / std::max(1, found)); };
  std::printf("rendered cell (%zu images, 1920x1374, tilts <= 4 deg, stacks 0..2): RMSE X %.3f Y %.3f Z %.3f mm, "
              "U %.3f V %.3f W %.3f deg; pick success (2 mm, 1 deg) %d/%zu; locate mean %.2f ms, max %.2f ms wall, %.2f ms CPU "
              "(one thread)\n",
              kImages, rmse(0), rmse(1), rmse(2), rmse(3), rmse(4), rmse(5), success, kImages, ms_sum / kImages, ms_max,
              cpu_sum / kImages);
  // The issue's targets for the model-based method.
  EXPECT_EQ(found, static_cast<int>(kImages));
  EXPECT_LE(rmse(0), 0.5);
  EXPECT_LE(rmse(1), 0.5);
  EXPECT_LE(rmse(2), 1.0);
  EXPECT_LE(rmse(3), 0.3);
  EXPECT_GE(success, static_cast<int>(kImages));  // >= 99 % of 24 is all of them
  EXPECT_LE(cpu_sum / kImages, 30.0);  // CPU time: wall time grows with whatever shares the cores

  // The empty bin: no block, found false, a PoseMsg nobody may act on.
  auto empty = est.locate(to_bgr(renderer.render(nullptr, 7)));
  ASSERT_TRUE(empty.has_value());
  EXPECT_FALSE(empty->found);
  EXPECT_FALSE(bp::to_pose_msg(*empty, "stage", 1, 0).usable());
}

}  // namespace
}  // namespace edgepose::test
