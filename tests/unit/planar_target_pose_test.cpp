// SPDX-License-Identifier: Apache-2.0
// Pose from synthetic views of a real image: graf1 as the target, rendered with cv::warpPerspective
// through a pinhole camera at known poses (the poses are the ground truth: they are set here,
// not computed by the code under test); no-target images; tracking; bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/planar_target.hpp"
#include "planar_target_samples.hpp"

namespace pt = edgepose::est::planar_target;

namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 720;
constexpr double kTargetW = 0.80;  // m: graf1 is 800 x 640 px -> 1 mm per template pixel
constexpr double kTargetH = 0.64;

pt::CameraIntrinsics camera() {
  pt::CameraIntrinsics cam;
  cam.K = cv::Matx33d(900, 0, 640, 0, 900, 360, 0, 0, 1);
  cam.width = kWidth;
  cam.height = kHeight;
  return cam;
}

// T_cam_target for a target `distance_m` ahead, tilted by `tilt_deg` about `axis` (target
// frame) and rolled by `roll_deg` about the optical axis, its centre offset by (dx, dy) m.
Eigen::Matrix4d pose(double distance_m, double tilt_deg, Eigen::Vector3d axis, double roll_deg = 0.0,
                     double dx = 0.0, double dy = 0.0) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const double d2r = M_PI / 180.0;
  T.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(roll_deg * d2r, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(tilt_deg * d2r, axis.normalized())).toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(dx, dy, distance_m);
  return T;
}

// Image = K [r1 r2 t] S template, S: template pixel -> target metres (origin at the centre).
cv::Mat render(const cv::Mat& tmpl, const Eigen::Matrix4d& T, const pt::CameraIntrinsics& cam, std::uint64_t seed) {
  const double sx = kTargetW / tmpl.cols, sy = kTargetH / tmpl.rows;
  const cv::Matx33d S(sx, 0, -0.5 * kTargetW, 0, sy, -0.5 * kTargetH, 0, 0, 1);
  const cv::Matx33d Rt(T(0, 0), T(0, 1), T(0, 3), T(1, 0), T(1, 1), T(1, 3), T(2, 0), T(2, 1), T(2, 3));
  const cv::Matx33d H = cam.K * Rt * S;
  cv::Mat img(kHeight, kWidth, CV_8UC1, cv::Scalar(110));
  cv::RNG rng(seed);
  cv::Mat noise(kHeight, kWidth, CV_8UC1);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  img += noise;  // a plain, slightly noisy wall around the target
  cv::warpPerspective(tmpl, img, H, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::Mat sensor(kHeight, kWidth, CV_16SC1);
  rng.fill(sensor, cv::RNG::NORMAL, 0, 2);  // sensor noise, sigma 2 grey levels
  cv::Mat out;
  cv::add(img, sensor, out, cv::noArray(), CV_8U);
  return out;
}

double rotation_error_deg(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  const Eigen::Matrix3d dR = a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>();
  return Eigen::AngleAxisd(dR).angle() * 180.0 / M_PI;
}

class PlanarTargetPose : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = edgepose::test::opencv_samples_dir();
    if (dir.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable: fetch_opencv_samples.sh could not get opencv-doc ***";
    tmpl_ = cv::imread(dir + "/graf1.png", cv::IMREAD_GRAYSCALE);
    other_ = cv::imread(dir + "/baboon.jpg", cv::IMREAD_GRAYSCALE);
    room_ = cv::imread(dir + "/box_in_scene.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(tmpl_.empty());
    ASSERT_FALSE(other_.empty());
    ASSERT_FALSE(room_.empty());
  }
  cv::Mat tmpl_, other_, room_;
};

struct Case {
  double distance_m, tilt_deg;
  Eigen::Vector3d axis;
  double roll_deg, dx, dy;
};

void run_cases(const cv::Mat& tmpl, pt::Detector detector, const char* name) {
  pt::PlanarTargetLocator::Config config;
  config.detector = detector;
  config.tracking = false;
  pt::PlanarTargetLocator locator(config, {});
  ASSERT_TRUE(locator.configure_template(tmpl).has_value());
  ASSERT_TRUE(locator.configure_target(kTargetW, kTargetH, camera()).has_value());
  const Case cases[] = {
      {1.0, 0, {1, 0, 0}, 0, 0, 0},         {1.5, 20, {1, 0, 0}, 10, 0.1, -0.05},
      {2.0, 35, {0, 1, 0}, -15, -0.2, 0.1}, {1.2, 45, {1, 1, 0}, 30, 0.05, 0.05},
      {2.5, 10, {0, 1, 0}, 90, 0.3, 0.0},   {0.9, 50, {1, 0, 0}, 0, 0, 0},
  };
  int found = 0;
  std::uint64_t seed = 1;
  for (const Case& c : cases) {
    const Eigen::Matrix4d T_true = pose(c.distance_m, c.tilt_deg, c.axis, c.roll_deg, c.dx, c.dy);
    const cv::Mat img = render(tmpl, T_true, camera(), seed++);
    auto r = locator.locate(img);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    const double dt = (r->T_cam_target.topRightCorner<3, 1>() - T_true.topRightCorner<3, 1>()).norm();
    const double range = T_true.topRightCorner<3, 1>().norm();
    const double dr = rotation_error_deg(r->T_cam_target, T_true);
    std::printf("%s d=%.1f m tilt=%2.0f roll=%3.0f: found=%d inliers=%d reproj=%.2f px  t err %.2f %% of range  R err %.2f deg"
                "  sigma_t=%.1f mm\n", name, c.distance_m, c.tilt_deg, c.roll_deg, r->found, r->homography.inliers,
                r->reproj_px, 100.0 * dt / range, dr, 1e3 * std::sqrt(r->covariance.topLeftCorner<3, 3>().trace()));
    if (!r->found) continue;
    ++found;
    EXPECT_EQ(r->status, edgepose::core::PoseStatus::ok);
    EXPECT_LT(dt / range, 0.01) << name << " at " << c.distance_m << " m, tilt " << c.tilt_deg;
    EXPECT_LT(dr, 1.0) << name << " at " << c.distance_m << " m, tilt " << c.tilt_deg;
    // The reported uncertainty is finite, positive, and the true error is within it: |dt| below
    // 5 sigma_t (+ 0.5 mm for the rendering's own interpolation bias).
    EXPECT_GT(r->covariance(5, 5), 0.0);
    EXPECT_TRUE(std::isfinite(r->covariance(5, 5)));
    EXPECT_LT(dt, 5.0 * std::sqrt(r->covariance.topLeftCorner<3, 3>().trace()) + 5e-4) << name << " at " << c.distance_m;
    // As a PoseMsg: target in cam, the same transform, covariance and a quality in (0, 1].
    const auto msg = pt::PlanarTargetLocator::to_pose(*r, {}, 7);
    EXPECT_EQ(msg.parent.view(), "cam");
    EXPECT_EQ(msg.child.view(), "target");
    EXPECT_TRUE(msg.T_parent_child.matrix().isApprox(r->T_cam_target));
    EXPECT_TRUE(msg.usable());
    EXPECT_GT(msg.quality, 0.0f);
    EXPECT_LE(msg.quality, 1.0f);
    EXPECT_EQ(msg.sequence, 7u);
  }
  EXPECT_EQ(found, static_cast<int>(std::size(cases))) << name;
}

}  // namespace

TEST_F(PlanarTargetPose, FastHessianSyntheticPosesWithinTolerance) { run_cases(tmpl_, pt::Detector::fast_hessian, "fast-hessian"); }
TEST_F(PlanarTargetPose, OrbSyntheticPosesWithinTolerance) { run_cases(tmpl_, pt::Detector::orb, "orb"); }

TEST_F(PlanarTargetPose, ImageWithoutTargetIsNoTarget) {
  for (pt::Detector detector : {pt::Detector::fast_hessian, pt::Detector::orb}) {
    pt::PlanarTargetLocator::Config config;
    config.detector = detector;
    pt::PlanarTargetLocator locator(config, {});
    ASSERT_TRUE(locator.configure_template(tmpl_).has_value());
    ASSERT_TRUE(locator.configure_target(kTargetW, kTargetH, camera()).has_value());
    // Real, textured photographs that do not contain the target, and a blank wall.
    cv::Mat scene, room;
    cv::resize(other_, scene, cv::Size(kWidth, kHeight));
    cv::resize(room_, room, cv::Size(kWidth, kHeight));
    const cv::Mat blank(kHeight, kWidth, CV_8UC1, cv::Scalar(128));
    for (const cv::Mat& img : {scene, room, blank}) {
      auto r = locator.locate(img);
      ASSERT_TRUE(r.has_value());
      EXPECT_FALSE(r->found);
      EXPECT_EQ(r->status, edgepose::core::PoseStatus::no_target);
      EXPECT_TRUE(r->T_cam_target.isIdentity());  // never a pose
      const auto msg = pt::PlanarTargetLocator::to_pose(*r, {}, 1);
      EXPECT_FALSE(msg.usable());
      EXPECT_FALSE(msg.has_covariance());
      EXPECT_EQ(msg.quality, 0.0f);
    }
  }
}

// A sequence: the target drifts and turns a little each frame; tracking keeps it, and a frame
// without it falls back to a full search that then finds it again.
TEST_F(PlanarTargetPose, TrackingFollowsAndRecovers) {
  pt::PlanarTargetLocator locator(pt::PlanarTargetLocator::Config{}, {});
  ASSERT_TRUE(locator.configure_template(tmpl_).has_value());
  ASSERT_TRUE(locator.configure_target(kTargetW, kTargetH, camera()).has_value());
  int tracked = 0;
  double track_ms = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Matrix4d T_true = pose(1.6 - 0.05 * k, 10.0 + 2.0 * k, {1, 0.3, 0}, 3.0 * k, 0.02 * k, -0.01 * k);
    const cv::Mat img = k == 5 ? cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(90)) : render(tmpl_, T_true, camera(), 100 + k);
    const auto t0 = std::chrono::steady_clock::now();
    auto r = locator.locate(img);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(r.has_value());
    if (k == 5) {
      EXPECT_FALSE(r->found);
      continue;
    }
    ASSERT_TRUE(r->found) << "frame " << k;
    const double range = T_true.topRightCorner<3, 1>().norm();
    EXPECT_LT((r->T_cam_target.topRightCorner<3, 1>() - T_true.topRightCorner<3, 1>()).norm() / range, 0.01) << k;
    EXPECT_LT(rotation_error_deg(r->T_cam_target, T_true), 1.0) << k;
    // Frame 0 and the frame after the gap are full searches; the others come from the track.
    EXPECT_EQ(r->homography.tracked, k != 0 && k != 6) << "frame " << k;
    if (r->homography.tracked) {
      ++tracked;
      track_ms += ms;
    }
  }
  std::printf("tracking: %d frames, %.1f ms per tracked 1280x720 frame\n", tracked, track_ms / tracked);
}

TEST_F(PlanarTargetPose, BadInputIsAnError) {
  pt::PlanarTargetLocator locator(pt::PlanarTargetLocator::Config{}, {});
  // A template without texture has too few features.
  auto blank = locator.configure_template(cv::Mat(200, 200, CV_8UC1, cv::Scalar(100)));
  ASSERT_FALSE(blank.has_value());
  EXPECT_EQ(blank.error().code, edgepose::core::Errc::invalid_argument);
  EXPECT_NE(blank.error().message().find("features"), std::string_view::npos);
  // locate before configuration, then an image of the wrong size, then the wrong type.
  EXPECT_EQ(locator.locate(cv::Mat(kHeight, kWidth, CV_8UC1)).error().code, edgepose::core::Errc::invalid_state);
  ASSERT_TRUE(locator.configure_template(tmpl_).has_value());
  ASSERT_TRUE(locator.configure_target(kTargetW, kTargetH, camera()).has_value());
  EXPECT_EQ(locator.locate(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))).error().code, edgepose::core::Errc::invalid_argument);
  EXPECT_EQ(locator.locate(cv::Mat(kHeight, kWidth, CV_32FC1, cv::Scalar(0))).error().code,
            edgepose::core::Errc::invalid_argument);
  EXPECT_EQ(locator.configure_target(0.0, 1.0, camera()).error().code, edgepose::core::Errc::invalid_argument);
}

// Far and small (0.4 x 0.32 m at 2.5-3.5 m, ~100-150 px wide): the planar tilt ambiguity shows up.
// Whatever is found must be either right (status ok: R <= 5 deg, t <= 5 %) or flagged
// (status degenerate, rx and ry marked): never a confident mirrored tilt.
TEST_F(PlanarTargetPose, FarSmallTargetIsRightOrFlaggedAmbiguous) {
  pt::PlanarTargetLocator::Config config;
  config.tracking = false;
  pt::PlanarTargetLocator locator(config, {});
  ASSERT_TRUE(locator.configure_template(tmpl_).has_value());
  const double w = 0.40, h = 0.32;
  ASSERT_TRUE(locator.configure_target(w, h, camera()).has_value());
  int found = 0, flagged = 0;
  std::uint64_t seed = 40;
  for (double d : {2.5, 3.0, 3.5}) {
    for (double tilt : {5.0, 15.0, 30.0}) {
      const Eigen::Matrix4d T = pose(d, tilt, {1, 0.4, 0}, 20.0);
      // Render at the smaller size: S maps template px -> metres of a 0.4 m target.
      const double sx = w / tmpl_.cols, sy = h / tmpl_.rows;
      const cv::Matx33d S(sx, 0, -0.5 * w, 0, sy, -0.5 * h, 0, 0, 1);
      const cv::Matx33d Rt(T(0, 0), T(0, 1), T(0, 3), T(1, 0), T(1, 1), T(1, 3), T(2, 0), T(2, 1), T(2, 3));
      cv::Mat img(kHeight, kWidth, CV_8UC1, cv::Scalar(110));
      cv::warpPerspective(tmpl_, img, camera().K * Rt * S, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
      cv::Mat noise(kHeight, kWidth, CV_16SC1);
      cv::RNG(seed++).fill(noise, cv::RNG::NORMAL, 0, 2);
      cv::Mat view;
      cv::add(img, noise, view, cv::noArray(), CV_8U);
      auto r = locator.locate(view);
      ASSERT_TRUE(r.has_value());
      if (!r->found) continue;
      ++found;
      const double dt = (r->T_cam_target.topRightCorner<3, 1>() - T.topRightCorner<3, 1>()).norm() / d;
      const double dr = rotation_error_deg(r->T_cam_target, T);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(r->covariance.bottomRightCorner<3, 3>());
      std::printf("far d=%.1f tilt=%2.0f: status %s, ambiguity %.2f, sigma_R max %.2f deg, t err %.2f %%, R err %.2f deg\n", d,
                  tilt, edgepose::core::to_string(r->status).data(), r->ambiguity_ratio,
                  std::sqrt(rot.eigenvalues().maxCoeff()) * 180.0 / M_PI, 100.0 * dt, dr);
      EXPECT_LT(dt, 0.05);  // the position holds either way
      if (r->status == edgepose::core::PoseStatus::degenerate) {
        ++flagged;
        EXPECT_EQ(r->degenerate_axes, (1u << 3) | (1u << 4));
        EXPECT_EQ(pt::PlanarTargetLocator::to_pose(*r, {}, 0).degenerate_axes, r->degenerate_axes);
      } else {
        EXPECT_EQ(r->status, edgepose::core::PoseStatus::ok);
        EXPECT_LT(dr, 5.0) << "a confident pose with a wrong tilt at " << d << " m, tilt " << tilt;
      }
    }
  }
  std::printf("far small target: %d of 9 found, %d flagged ambiguous\n", found, flagged);
  EXPECT_GE(found, 6);
}
