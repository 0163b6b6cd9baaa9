// SPDX-License-Identifier: Apache-2.0
// Model-based block pose on analytic scenes (binpick_pnp_scene.hpp): corner order, accuracy over
// random poses against the exact pose the scene was drawn from (modulo the block's 180-degree
// turn), the symmetry's canonical U range, the IPPE choice under a tilted camera, the hand-eye
// frame, Epson numbers and a PoseSink, and bad input (no block, cut block, two blocks, wrong size/type).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <random>

#include "binpick_pnp_scene.hpp"
#include "edgepose/est/bin_picking/block_edges.hpp"
#include "edgepose/est/bin_picking/block_pose.hpp"
#include "edgepose/est/bin_picking/block_pose_frames.hpp"
#include "edgepose/hal/mock/mock_pose_sink.hpp"
#include "test_files.hpp"

namespace bp = edgepose::est::binpick;
using namespace edgepose::test::binpick_pnp;

namespace edgepose::test {
namespace {

// CPU time of this thread (ms): the one-core cost of a call, whatever else shares the machine.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Block lying flat at (x, y) on the floor with yaw u (floor frame), as camera-from-block (its
// centre half the thickness above the floor).
Eigen::Matrix4d block_on_floor(const Eigen::Matrix4d& T_cam_floor, double x, double y, double u) {
  return T_cam_floor * make_T(x, y, 0.00325, u, 0.0, 0.0);
}

double signed_area(const std::array<Eigen::Vector2d, 4>& c) {
  double s = 0;
  for (std::size_t i = 0; i < 4; ++i) s += c[i].x() * c[(i + 1) % 4].y() - c[(i + 1) % 4].x() * c[i].y();
  return 0.5 * s;
}

TEST(BinpickPnpCorners, FaceUpTopFaceProjectsInTheEstimatorsOrder) {
  // The estimator pairs image corners 0..3 with (-L/2,-W/2), (L/2,-W/2), (L/2,W/2), (-L/2,W/2):
  // projecting those for face-up blocks at many yaws must give a negative signed area, long side
  // first, which order_corners() must leave as it is (or turn by two: the symmetry).
  const auto cam = basler_camera();
  const Eigen::Matrix4d T_cam_floor = camera_over_floor(0.7, 5 * kDeg);
  for (int i = 0; i < 36; ++i) {
    const Eigen::Matrix4d T = block_on_floor(T_cam_floor, 0.02, -0.01, (i * 10 + 3) * kDeg);
    std::array<Eigen::Vector2d, 4> c;
    const double X[4][2] = {{-0.072, -0.01}, {0.072, -0.01}, {0.072, 0.01}, {-0.072, 0.01}};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = T.topLeftCorner<3, 3>() * Eigen::Vector3d(X[k][0], X[k][1], 0.00325) + T.topRightCorner<3, 1>();
      c[static_cast<std::size_t>(k)] = Eigen::Vector2d(cam.K(0, 0) * p.x() / p.z() + cam.K(0, 2), cam.K(1, 1) * p.y() / p.z() + cam.K(1, 2));
    }
    EXPECT_LT(signed_area(c), 0.0) << "yaw " << i * 10 + 3;
    auto ordered = c;
    bp::order_corners(ordered);
    const bool same = (ordered[0] - c[0]).norm() < 1e-9 && (ordered[1] - c[1]).norm() < 1e-9;
    const bool turned = (ordered[0] - c[2]).norm() < 1e-9 && (ordered[1] - c[3]).norm() < 1e-9;
    EXPECT_TRUE(same || turned) << "yaw " << i * 10 + 3;
    // A start at corner 1 or 3 (short side first), or the reverse winding, is reordered.
    std::array<Eigen::Vector2d, 4> shuffled = {c[1], c[0], c[3], c[2]};
    bp::order_corners(shuffled);
    EXPECT_LT(signed_area(shuffled), 0.0);
    EXPECT_GT((shuffled[1] - shuffled[0]).norm(), (shuffled[2] - shuffled[1]).norm());
  }
}

struct Stat {
  double sx = 0, sy = 0, sz = 0, su = 0, stilt = 0;
  int n = 0, success = 0, found = 0;
  double max_dt = 0, max_du = 0;
  void add(const PoseError& e) {
    ++n;
    sx += e.dt.x() * e.dt.x();
    sy += e.dt.y() * e.dt.y();
    sz += e.dt.z() * e.dt.z();
    su += e.du_rad * e.du_rad;
    stilt += e.tilt_rad * e.tilt_rad;
    max_dt = std::max(max_dt, e.dt.norm());
    max_du = std::max(max_du, std::abs(e.du_rad));
    if (e.dt.norm() <= 2e-3 && std::abs(e.du_rad) <= 1 * kDeg) ++success;
  }
  double rmse(double s) const { return std::sqrt(s / std::max(1, n)); }
};

TEST(BinpickPnpAccuracy, RandomPosesOnTheFloorMeetTheIssueTargets) {
  // One installed camera 0.7 m over the bin floor, tilted 4 deg; the estimator knows the floor's
  // up direction (as it does from the hand-eye). Blocks anywhere in view, any yaw.
  const auto cam = basler_camera();
  const Eigen::Matrix4d T_cam_floor = camera_over_floor(0.7, 4 * kDeg);
  bp::BlockPoseConfig cfg;
  cfg.floor_up_cam = T_cam_floor.block<3, 1>(0, 2);
  cfg.tilt_prior_sigma_deg = 1.0;  // the blocks lie flat on the one floor here
  bp::BlockPoseEstimator est(cfg, cam);
  std::mt19937 rng(7);  // seeded: the same 40 scenes every run
  std::uniform_real_distribution<double> ux(-0.12, 0.12), uy(-0.08, 0.08), uyaw(-kPi, kPi);
  Stat st;
  double ms_sum = 0, ms_max = 0, cpu_sum = 0;
  int within_5sigma = 0;
  cv::setNumThreads(1);
  for (int i = 0; i < 40; ++i) {
    Eigen::Matrix4d truth;
    do {  // a pose of the block wholly in view (20 px margin)
      truth = block_on_floor(T_cam_floor, ux(rng), uy(rng), uyaw(rng));
    } while (!in_view(cam, truth, 20.0));
    const cv::Mat img = render(cam, {truth}, Shading{}, 100 + i);
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    auto r = est.locate(img);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    cpu_sum += thread_cpu_ms() - c0;
    ms_sum += ms;
    ms_max = std::max(ms_max, ms);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    if (!r->found) {
      ADD_FAILURE() << "scene " << i << ": not found (" << bp::to_string(r->miss) << ")";
      continue;
    }
    ++st.found;
    const PoseError e = pose_error(r->T_parent_block, truth);
    st.add(e);
    if (e.dt.norm() > 2e-3 || std::abs(e.du_rad) > kDeg) {
      const Eigen::Matrix4d T_floor_block = T_cam_floor.inverse() * truth;
      std::printf("  miss-pick scene %d: block at floor (%.4f, %.4f) yaw %.1f deg: dt %.2f %.2f %.2f mm, dU %.2f deg, tilt %.2f deg\n", i,
                  T_floor_block(0, 3), T_floor_block(1, 3), std::atan2(T_floor_block(1, 0), T_floor_block(0, 0)) / kDeg,
                  e.dt.x() * 1e3, e.dt.y() * 1e3, e.dt.z() * 1e3, e.du_rad / kDeg, e.tilt_rad / kDeg);
    }
    // U of the reported pose lies in the canonical range (-90, 90] deg.
    const double u = std::atan2(r->T_parent_block(1, 0), r->T_parent_block(0, 0));
    EXPECT_GT(u, -kPi / 2);
    EXPECT_LE(u, kPi / 2);
    // The covariance's translation sigmas cover the error (5 sigma, per axis).
    bool ok = true;
    for (int a = 0; a < 3; ++a) ok = ok && std::abs(e.dt(a)) <= 5.0 * std::sqrt(r->covariance(a, a)) + 1e-5;
    within_5sigma += ok ? 1 : 0;
  }
  std::printf("analytic scenes (40, 1920x1374, noise 2, blur 0.7, floor prior 1 deg): RMSE x %.3f y %.3f z %.3f mm, U %.3f deg, tilt %.3f deg; "
              "max |dt| %.3f mm, max |dU| %.3f deg; success %d/%d; within 5 sigma (1e-5 m slack) %d; "
              "locate mean %.2f ms max %.2f ms wall, %.2f ms CPU (one thread)\n",
              st.rmse(st.sx) * 1e3, st.rmse(st.sy) * 1e3, st.rmse(st.sz) * 1e3, st.rmse(st.su) / kDeg,
              st.rmse(st.stilt) / kDeg, st.max_dt * 1e3, st.max_du / kDeg, st.success, st.n, within_5sigma, ms_sum / 40,
              ms_max, cpu_sum / 40);
  // The issue's targets: RMSE <= 0.5 mm X/Y, <= 1 mm Z, <= 0.3 deg U, success (2 mm, 1 deg) >= 99 %
  // (of 40: all), <= 30 ms per image on one core.
  EXPECT_EQ(st.found, 40);
  EXPECT_LE(st.rmse(st.sx), 0.5e-3);
  EXPECT_LE(st.rmse(st.sy), 0.5e-3);
  EXPECT_LE(st.rmse(st.sz), 1.0e-3);
  EXPECT_LE(st.rmse(st.su), 0.3 * kDeg);
  EXPECT_GE(st.success, 40);
  EXPECT_GE(within_5sigma, 36);
  // Time per image is a benchmark figure (printed above; tools/bench/run_binpick_compare.sh), not a
  // unit-test assertion: under qemu-user the same code takes 4x longer.
}

TEST(BinpickPnpAccuracy, CornersOnlyWithoutTheFloorPriorStillFindEveryBlock) {
  // The same kind of scenes with tilt_prior_sigma_deg = 0: the corners alone (after the
  // two-edge correction) must meet the targets too; the prior only tightens tilt and Z.
  const auto cam = basler_camera();
  const Eigen::Matrix4d T_cam_floor = camera_over_floor(0.7, 4 * kDeg);
  bp::BlockPoseConfig cfg;
  cfg.floor_up_cam = T_cam_floor.block<3, 1>(0, 2);
  cfg.tilt_prior_sigma_deg = 0.0;
  bp::BlockPoseEstimator est(cfg, cam);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> ux(-0.12, 0.12), uy(-0.08, 0.08), uyaw(-kPi, kPi);
  Stat st;
  for (int i = 0; i < 20; ++i) {
    Eigen::Matrix4d truth;
    do {
      truth = block_on_floor(T_cam_floor, ux(rng), uy(rng), uyaw(rng));
    } while (!in_view(cam, truth, 20.0));
    auto r = est.locate(render(cam, {truth}, Shading{}, 300 + i));
    ASSERT_TRUE(r && r->found) << i;
    st.add(pose_error(r->T_parent_block, truth));
  }
  std::printf("corners only (20 scenes): RMSE x %.3f y %.3f z %.3f mm, U %.3f deg, tilt %.3f deg; success %d/%d; "
              "IPPE ambiguity decided by the floor in %llu\n",
              st.rmse(st.sx) * 1e3, st.rmse(st.sy) * 1e3, st.rmse(st.sz) * 1e3, st.rmse(st.su) / kDeg,
              st.rmse(st.stilt) / kDeg, st.success, st.n, static_cast<unsigned long long>(est.stats().chosen_by_prior));
  EXPECT_LE(st.rmse(st.sx), 0.5e-3);
  EXPECT_LE(st.rmse(st.sy), 0.5e-3);
  EXPECT_LE(st.rmse(st.sz), 1.0e-3);
  EXPECT_LE(st.rmse(st.su), 0.3 * kDeg);
  EXPECT_GE(st.success, 20);
}

TEST(BinpickPnpSymmetry, BlockTurnedHalfWayGivesTheSamePoseAndCanonicalU) {
  const auto cam = basler_camera();
  bp::BlockPoseEstimator est({}, cam);
  const Eigen::Matrix4d T_cam_floor = camera_over_floor(0.7, 0.0);
  for (double yaw_deg : {10.0, 75.0, 89.0, 91.0, 135.0, -120.0}) {
    const Eigen::Matrix4d a = block_on_floor(T_cam_floor, 0.03, 0.01, yaw_deg * kDeg);
    const Eigen::Matrix4d b = block_on_floor(T_cam_floor, 0.03, 0.01, (yaw_deg + 180.0) * kDeg);
    auto ra = est.locate(render(cam, {a}, Shading{}, 1));
    auto rb = est.locate(render(cam, {b}, Shading{}, 1));
    ASSERT_TRUE(ra && ra->found && rb && rb->found) << yaw_deg;
    // Same image, so the same canonical pose; and the truth up to the turn.
    EXPECT_LT((ra->T_parent_block - rb->T_parent_block).cwiseAbs().maxCoeff(), 1e-9) << yaw_deg;
    const PoseError e = pose_error(ra->T_parent_block, a);
    EXPECT_LT(std::abs(e.du_rad), 0.3 * kDeg) << yaw_deg;
    EXPECT_LT(e.angle_rad, 1.0 * kDeg) << yaw_deg;  // tilt included (see the accuracy test)
    // Canonical U (in the camera frame) is the yaw folded into (-90, 90]: the camera looks
    // straight down with cam x = floor x, cam y = -floor y, so U_cam = -yaw (mod 180).
    double expect = -yaw_deg;
    while (expect > 90.0) expect -= 180.0;
    while (expect <= -90.0) expect += 180.0;
    const double u = std::atan2(ra->T_parent_block(1, 0), ra->T_parent_block(0, 0)) / kDeg;
    EXPECT_NEAR(u, expect, 0.3) << yaw_deg;
  }
  // The flip: a block lying on its other large face (truth turned 180 deg about its x axis) looks
  // the same; the reported pose keeps z out of the visible face, i.e. equals truth * Rx(pi)
  // (modulo the half turn about z).
  {
    const Eigen::Matrix4d up = block_on_floor(T_cam_floor, -0.02, 0.0, 30 * kDeg);
    const Eigen::Matrix4d flipped = up * make_T(0, 0, 0, 0, 0, kPi);
    auto r = est.locate(render(cam, {flipped}, Shading{}, 2));
    ASSERT_TRUE(r && r->found);
    EXPECT_LT(pose_error(r->T_parent_block, up).angle_rad, 1.0 * kDeg);
    EXPECT_LT(pose_error(r->T_parent_block, up).dt.norm(), 0.5e-3);
    EXPECT_LT(r->T_parent_block(2, 2), 0.0);  // block z towards the camera (camera z points away)
  }
  // canonical_block_pose on a hand-made pose: U = 120 deg turns to -60 deg, the origin stays,
  // the rotation covariance's x/y cross terms with t flip sign.
  Eigen::Matrix4d T = make_T(0.1, 0.2, 0.3, 120 * kDeg, 0, 0);
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Identity();
  cov(0, 3) = cov(3, 0) = 0.5;
  const Eigen::Matrix4d c = bp::canonical_block_pose(T, &cov);
  EXPECT_NEAR(std::atan2(c(1, 0), c(0, 0)) / kDeg, -60.0, 1e-9);
  EXPECT_LT((c.topRightCorner<3, 1>() - T.topRightCorner<3, 1>()).norm(), 1e-15);
  EXPECT_LT((c.block<3, 1>(0, 2) - T.block<3, 1>(0, 2)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(cov(0, 3), -0.5);
  EXPECT_DOUBLE_EQ(cov(3, 3), 1.0);
}

TEST(BinpickPnpAmbiguity, TiltedCameraChoosesTheFloorSolution) {
  // A camera tilted 25 deg to the floor, told the floor's up direction: the reported top-face
  // normal must be the floor's (tilt of the block ~0), not IPPE's mirrored tilt.
  const auto cam = basler_camera();
  const Eigen::Matrix4d T_cam_floor = camera_over_floor(0.7, 25 * kDeg);
  bp::BlockPoseConfig cfg;
  cfg.floor_up_cam = T_cam_floor.block<3, 1>(0, 2);
  bp::BlockPoseEstimator est(cfg, cam);
  int prior = 0;
  for (int i = 0; i < 8; ++i) {
    // Around the floor point on the optical axis: camera (0, 0, 0.7) looking along -z tilted
    // about x by 25 deg meets the floor at y = -0.7 tan(25 deg) (floor frame).
    const Eigen::Vector3d ray = T_cam_floor.topLeftCorner<3, 3>().transpose().col(2);
    const Eigen::Vector3d centre = -T_cam_floor.topLeftCorner<3, 3>().transpose() * T_cam_floor.topRightCorner<3, 1>();
    const Eigen::Vector3d hit = centre - ray * (centre.z() / ray.z());
    const Eigen::Matrix4d truth = block_on_floor(T_cam_floor, hit.x() + 0.01 * i - 0.04, hit.y(), i * 23 * kDeg);
    ASSERT_TRUE(in_view(cam, truth, 10.0)) << i;
    auto r = est.locate(render(cam, {truth}, Shading{}, 50 + i));
    ASSERT_TRUE(r && r->found) << i;
    const PoseError e = pose_error(r->T_parent_block, truth);
    EXPECT_LT(e.tilt_rad, 3 * kDeg) << i;
    EXPECT_LT(e.dt.norm(), 2e-3) << i;
    EXPECT_LT(r->tilt_deg, 3.0) << i;
    prior += r->chosen_by_prior ? 1 : 0;
  }
  std::printf("tilted camera: %d of 8 poses chosen by the floor prior\n", prior);
}

TEST(BinpickPnpFrames, HandEyeGivesBaseFramePoseInEpsonNumbers) {
  // Truth written as Epson numbers in the base frame; the camera hangs at a known T_base_cam.
  const auto cam = basler_camera();
  Eigen::Matrix4d T_base_cam = Eigen::Matrix4d::Identity();
  T_base_cam.topLeftCorner<3, 3>() =
      (Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX())).toRotationMatrix();
  T_base_cam.topRightCorner<3, 1>() = Eigen::Vector3d(0.40, -0.10, 0.75);
  const std::string dir = scratch_dir("binpick_pnp_frames");
  const std::string he = dir + "/HE.yaml";
  {
    cv::FileStorage fs(he, cv::FileStorage::WRITE);
    cv::Mat m(4, 4, CV_64F);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m.at<double>(r, c) = T_base_cam(r, c);
    }
    fs << "T" << m;
  }
  auto T_read = bp::read_hand_eye(he.c_str());
  ASSERT_TRUE(T_read.has_value()) << T_read.error().message();
  EXPECT_LT((*T_read - T_base_cam).cwiseAbs().maxCoeff(), 1e-12);
  bp::BlockPoseConfig cfg;
  cfg.floor_up_cam = T_base_cam.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d::UnitZ();
  bp::BlockPoseEstimator est(cfg, cam);
  const double X = 0.42, Y = -0.08, Z = 0.012, U = 37.0;  // mm-level numbers the robot would get
  const Eigen::Matrix4d T_base_block = make_T(X, Y, Z, U * kDeg, 0, 0);
  auto r = est.locate(render(cam, {T_base_cam.inverse() * T_base_block}, Shading{}, 3));
  ASSERT_TRUE(r && r->found);
  const bp::BlockPose in_base = bp::to_base_frame(*r, *T_read);
  const auto n = bp::to_xyzuvw_mm_deg(in_base.T_parent_block);
  EXPECT_NEAR(n[0], X * 1e3, 0.5);
  EXPECT_NEAR(n[1], Y * 1e3, 0.5);
  EXPECT_NEAR(n[2], Z * 1e3, 1.0);
  EXPECT_NEAR(n[3], U, 0.3);  // 37 deg is already in (-90, 90]
  EXPECT_NEAR(n[4], 0.0, 1.5);
  EXPECT_NEAR(n[5], 0.0, 3.0);
  const core::PoseMsg msg = bp::to_pose_msg(in_base, "base", 5, 1234);
  // Published through a PoseSink (the mock: the smallest complete one), it arrives unchanged.
  hal::mock::MockPoseSink sink({});
  ASSERT_TRUE(sink.configure().has_value());
  ASSERT_TRUE(sink.start().has_value());
  ASSERT_TRUE(sink.publish(msg).has_value());
  ASSERT_EQ(sink.recorded().size(), 1u);
  EXPECT_LT((sink.recorded()[0].T_parent_child.matrix() - in_base.T_parent_block).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(sink.recorded()[0].status, core::PoseStatus::ok);
  EXPECT_EQ(msg.status, core::PoseStatus::ok);
  EXPECT_TRUE(msg.has_covariance());
  EXPECT_EQ(msg.parent.view(), "base");
  EXPECT_EQ(msg.child.view(), "block");
  EXPECT_EQ(msg.sequence, 5u);
  EXPECT_GT(msg.quality, 0.0f);
  EXPECT_LT((msg.T_parent_child.matrix() - in_base.T_parent_block).cwiseAbs().maxCoeff(), 1e-15);
  // Covariance carried into the base frame: the translation block is rotated, so its trace stays.
  const double trace_base = in_base.covariance.topLeftCorner<3, 3>().trace();
  const double trace_cam = r->covariance.topLeftCorner<3, 3>().trace();
  EXPECT_NEAR(trace_base, trace_cam, 1e-12 * trace_cam);

  // Bad hand-eye files: missing, no T, 3x3, not a rotation.
  EXPECT_EQ(bp::read_hand_eye((dir + "/none.yaml").c_str()).error().code, core::Errc::not_found);
  auto write = [&](const char* name, const cv::Mat& m, const char* key) {
    const std::string p = dir + "/" + name;
    cv::FileStorage fs(p, cv::FileStorage::WRITE);
    fs << key << m;
    return p;
  };
  cv::Mat bad = cv::Mat::eye(4, 4, CV_64F);
  bad.at<double>(0, 0) = 2.0;
  EXPECT_EQ(bp::read_hand_eye(write("k.yaml", cv::Mat::eye(4, 4, CV_64F), "K").c_str()).error().code, core::Errc::corrupt_data);
  EXPECT_EQ(bp::read_hand_eye(write("3.yaml", cv::Mat::eye(3, 3, CV_64F), "T").c_str()).error().code, core::Errc::corrupt_data);
  EXPECT_EQ(bp::read_hand_eye(write("s.yaml", bad, "T").c_str()).error().code, core::Errc::corrupt_data);
  {
    std::ofstream f(dir + "/junk.yaml");
    f << "not: [a, matrix\n";
  }
  EXPECT_FALSE(bp::read_hand_eye((dir + "/junk.yaml").c_str()).has_value());
}

TEST(BinpickPnpBadInput, NoBlockCutBlockTwoBlocksWrongImage) {
  const auto cam = basler_camera();
  bp::BlockPoseEstimator est({}, cam);
  const Eigen::Matrix4d T_cam_floor = camera_over_floor(0.7, 0.0);
  // Empty floor: noise only, and a smooth illumination ramp.
  auto r = est.locate(render(cam, {}, Shading{}, 9));
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->found);
  EXPECT_EQ(r->status, core::PoseStatus::no_target);
  EXPECT_FALSE(bp::to_pose_msg(*r, "cam", 1, 0).usable());
  cv::Mat ramp(cam.height, cam.width, CV_8UC1);
  for (int y = 0; y < ramp.rows; ++y) ramp.row(y).setTo(cv::Scalar(40 + y * 150 / ramp.rows));
  r = est.locate(ramp);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->found);
  // A block cut by the image's right border.
  r = est.locate(render(cam, {block_on_floor(T_cam_floor, 0.16, 0.0, 0.1)}, Shading{}, 10));
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->found) << bp::to_string(r->miss);
  // A square plate (not this block): the corner fit or aspect test rejects it.
  cv::Mat square(cam.height, cam.width, CV_8UC1, cv::Scalar(45));
  cv::rectangle(square, cv::Rect(800, 500, 300, 300), cv::Scalar(200), cv::FILLED);
  r = est.locate(square);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->found);
  // Two separate blocks: both are counted; the pose is one of them (the larger in the image).
  const Eigen::Matrix4d a = block_on_floor(T_cam_floor, -0.05, -0.06, 0.2);
  const Eigen::Matrix4d b = block_on_floor(T_cam_floor, 0.02, 0.05, -0.3);
  r = est.locate(render(cam, {a, b}, Shading{}, 11));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->candidates, 2);
  ASSERT_TRUE(r->found);
  EXPECT_LT(std::min(pose_error(r->T_parent_block, a).dt.norm(), pose_error(r->T_parent_block, b).dt.norm()), 1e-3);
  // Wrong size and wrong pixel type: errors that say so.
  auto e = est.locate(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)));
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error().code, core::Errc::invalid_argument);
  EXPECT_NE(e.error().message().find("1920x1374"), std::string_view::npos) << e.error().message();
  e = est.locate(cv::Mat(cam.height, cam.width, CV_16UC1, cv::Scalar(0)));
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error().code, core::Errc::invalid_argument);
  EXPECT_EQ(est.stats().rejected_inputs, 2u);
  // A BGR image of the same scene gives the same pose as its grey one.
  const cv::Mat grey = render(cam, {a}, Shading{}, 12);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  auto rg = est.locate(grey);
  auto rc = est.locate(bgr);
  ASSERT_TRUE(rg && rg->found && rc && rc->found);
  EXPECT_LT((rg->T_parent_block - rc->T_parent_block).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace edgepose::test
