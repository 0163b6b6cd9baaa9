// SPDX-License-Identifier: Apache-2.0
// Photometric homography refinement and lens distortion: graf1 rendered at poses set here (the
// truth), once through a pinhole and once through a distorted lens whose pixels are mapped with
// OpenCV's own cv::undistortPoints (an implementation independent of LensDistortion).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/dense_homography.hpp"
#include "edgepose/est/planar_target/lens_distortion.hpp"
#include "edgepose/est/planar_target/planar_target.hpp"
#include "planar_target_samples.hpp"

namespace pt = edgepose::est::planar_target;

namespace {

constexpr double kW = 0.40, kH = 0.32;  // m, the rendered benchmark's target
const cv::Matx33d kK(900, 0, 640, 0, 900, 360, 0, 0, 1);

Eigen::Matrix4d pose(double d, double tilt_deg, double axis_deg, double roll_deg, double dx, double dy) {
  const double r = M_PI / 180.0;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const Eigen::Vector3d axis(std::cos(axis_deg * r), std::sin(axis_deg * r), 0.0);
  T.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(roll_deg * r, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(tilt_deg * r, axis)).toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(dx, dy, d);
  return T;
}

// Template px -> undistorted image px.
cv::Matx33d homography(const cv::Mat& tmpl, const Eigen::Matrix4d& T) {
  const cv::Matx33d S(kW / tmpl.cols, 0, -0.5 * kW, 0, kH / tmpl.rows, -0.5 * kH, 0, 0, 1);
  const cv::Matx33d Rt(T(0, 0), T(0, 1), T(0, 3), T(1, 0), T(1, 1), T(1, 3), T(2, 0), T(2, 1), T(2, 3));
  return kK * Rt * S;
}

// The target on a soft background with sensor noise sigma 2. With `dist`, each (distorted)
// output pixel is undistorted by cv::undistortPoints, then mapped into the template by H^-1.
cv::Mat render(const cv::Mat& tmpl, const Eigen::Matrix4d& T, const cv::Mat& dist, int seed) {
  cv::RNG rng(seed);
  cv::Mat img(720, 1280, CV_8UC1);
  rng.fill(img, cv::RNG::UNIFORM, 90, 150);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 6.0);
  const cv::Matx33d H = homography(tmpl, T);
  if (dist.empty()) {
    cv::warpPerspective(tmpl, img, H, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  } else {
    std::vector<cv::Point2f> px, und;
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) px.emplace_back(static_cast<float>(x), static_cast<float>(y));
    }
    cv::undistortPoints(px, und, kK, dist, cv::noArray(), kK,
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-6));
    cv::Mat mx(img.size(), CV_32F), my(img.size(), CV_32F);
    const cv::Matx33d Hi = H.inv();
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        const cv::Point2f u = und[static_cast<std::size_t>(y) * img.cols + x];
        const cv::Vec3d t = Hi * cv::Vec3d(u.x, u.y, 1.0);
        mx.at<float>(y, x) = static_cast<float>(t[0] / t[2]);
        my.at<float>(y, x) = static_cast<float>(t[1] / t[2]);
      }
    }
    cv::remap(tmpl, img, mx, my, cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  }
  cv::Mat noise(img.size(), CV_16SC1);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::Mat out;
  cv::add(img, noise, out, cv::noArray(), CV_8U);
  return out;
}

struct Errors {
  double t_pct, r_deg;
};
Errors errors(const Eigen::Matrix4d& got, const Eigen::Matrix4d& truth) {
  const Eigen::Vector3d t = truth.topRightCorner<3, 1>();
  return {100.0 * (got.topRightCorner<3, 1>() - t).norm() / t.norm(),
          Eigen::AngleAxisd(Eigen::Matrix3d(got.topLeftCorner<3, 3>().transpose() * truth.topLeftCorner<3, 3>())).angle() *
              180.0 / M_PI};
}

class PlanarTargetDense : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = edgepose::test::opencv_samples_dir();
    if (dir.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable ***";
    cv::setNumThreads(1);
    tmpl_ = cv::imread(dir + "/graf1.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(tmpl_.empty());
  }
  cv::Mat tmpl_;
};

}  // namespace

// The forward model against OpenCV's projectPoints (same coefficients), and the inverse round trip.
TEST(PlanarTargetLens, MatchesOpenCvModel) {
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.001, -0.0015, -0.01);
  const pt::LensDistortion lens(kK, dist);
  ASSERT_FALSE(lens.identity());
  for (cv::Point2d p : {cv::Point2d(640, 360), cv::Point2d(10, 10), cv::Point2d(1270, 700), cv::Point2d(300, 650)}) {
    const std::vector<cv::Point3d> ray = {cv::Point3d((p.x - 640) / 900.0, (p.y - 360) / 900.0, 1.0)};
    std::vector<cv::Point2d> cv_px;
    cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), kK, dist, cv_px);
    const cv::Point2d d = lens.distort(p);
    EXPECT_NEAR(d.x, cv_px[0].x, 1e-6);
    EXPECT_NEAR(d.y, cv_px[0].y, 1e-6);
    const cv::Point2d back = lens.undistort(d);
    EXPECT_NEAR(back.x, p.x, 0.05) << "corner at " << p;
    EXPECT_NEAR(back.y, p.y, 0.05);
  }
  EXPECT_TRUE(pt::LensDistortion(kK, cv::Mat::zeros(1, 5, CV_64F)).identity());
}

// DenseHomography alone: the true homography with its corners moved by 2-3 px converges back
// to within 0.25 px, also with a flat card over 30 % of the target and half the light; a
// homography 40 px off (outside its basin and its acceptance radius) is refused.
TEST_F(PlanarTargetDense, RefinesPerturbedHomography) {
  pt::DenseHomography dense(pt::DenseAlignConfig{}, 1280, 720);
  ASSERT_TRUE(dense.configure(tmpl_).has_value());
  const Eigen::Matrix4d T = pose(2.0, 35.0, 20.0, 15.0, 0.1, -0.05);
  const cv::Matx33d H = homography(tmpl_, T);
  const std::vector<cv::Point2f> quad = {{0, 0}, {800, 0}, {800, 640}, {0, 640}};
  std::vector<cv::Point2f> truth_px, moved_px;
  cv::perspectiveTransform(quad, truth_px, cv::Matx33f(H));
  const cv::Point2f shift[4] = {{2.5f, -1.5f}, {-2.0f, 2.0f}, {1.5f, 2.5f}, {-3.0f, -1.0f}};
  for (int i = 0; i < 4; ++i) moved_px.push_back(truth_px[static_cast<std::size_t>(i)] + shift[i]);
  const cv::Matx33d H0(cv::getPerspectiveTransform(quad, moved_px));
  auto corner_error = [&](const cv::Matx33d& Hr) {
    std::vector<cv::Point2f> got;
    cv::perspectiveTransform(quad, got, cv::Matx33f(Hr));
    double worst = 0.0;
    for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, static_cast<double>(cv::norm(got[i] - truth_px[i])));
    return worst;
  };
  cv::Mat img = render(tmpl_, T, cv::Mat(), 3);
  const pt::LensDistortion none;
  auto r = dense.refine(img, H0, none);
  EXPECT_TRUE(r.accepted);
  EXPECT_LT(r.error_after, r.error_before);
  EXPECT_LT(corner_error(r.H_image_template), 0.25) << "level " << r.level << ", " << r.iterations << " iterations";
  std::printf("clean: corner error %.3f px -> %.3f px, level %d, %d points\n", corner_error(H0),
              corner_error(r.H_image_template), r.level, r.points);

  // Occluded and darker: the card is a flat grey over 30 % of the target (as the bench's).
  cv::Mat card = tmpl_.clone();
  card(cv::Rect(100, 80, 440, 350)).setTo(cv::Scalar(160));
  cv::Mat dark = render(card, T, cv::Mat(), 4) * 0.5;
  r = dense.refine(dark, H0, none);
  EXPECT_TRUE(r.accepted);
  EXPECT_LT(corner_error(r.H_image_template), 0.25);
  std::printf("occluded + dark: corner error %.3f px\n", corner_error(r.H_image_template));

  for (auto& p : moved_px) p += cv::Point2f(40.0f, 0.0f);
  r = dense.refine(img, cv::Matx33d(cv::getPerspectiveTransform(quad, moved_px)), none);
  EXPECT_FALSE(r.accepted && corner_error(r.H_image_template) > 1.0) << "a far-off start must not be accepted wrongly";
}

// The locator on far views (0.4 m target at 3-4 m: 90-120 px), where keypoint noise limits the
// pose: with the refinement each is within 1 % / 1 deg and the mean rotation error drops.
TEST_F(PlanarTargetDense, FarViewsGainPrecision) {
  pt::CameraIntrinsics cam;
  cam.K = kK;
  cam.width = 1280;
  cam.height = 720;
  auto make = [&](bool dense) {
    pt::PlanarTargetLocator::Config c;
    c.tracking = false;
    c.detector = pt::Detector::orb;
    c.dense.enabled = dense;
    auto loc = std::make_unique<pt::PlanarTargetLocator>(c, pt::PlanarTargetLocator::Capacity{});
    EXPECT_TRUE(loc->configure_template(tmpl_).has_value());
    EXPECT_TRUE(loc->configure_target(kW, kH, cam).has_value());
    return loc;
  };
  auto with = make(true), without = make(false);
  double sum_with = 0.0, sum_without = 0.0;
  int n = 0;
  const Eigen::Matrix4d views[] = {pose(3.0, 0.0, 0.0, 30.0, 0.2, 0.1), pose(3.0, 30.0, 60.0, -40.0, -0.3, 0.0),
                                   pose(4.0, 20.0, 120.0, 10.0, 0.1, -0.2), pose(3.5, 40.0, 10.0, 80.0, 0.0, 0.1)};
  for (const Eigen::Matrix4d& T : views) {
    const cv::Mat img = render(tmpl_, T, cv::Mat(), 10 + n);
    auto a = with->locate(img);
    auto b = without->locate(img);
    ASSERT_TRUE(a.has_value());
    ASSERT_TRUE(b.has_value());
    ASSERT_TRUE(a->found) << "view " << n;
    ASSERT_TRUE(b->found) << "view " << n;
    EXPECT_TRUE(a->dense_refined) << "view " << n;
    const Errors ea = errors(a->T_cam_target, T), eb = errors(b->T_cam_target, T);
    std::printf("view %d at %.1f m: dense t %.2f %% R %.2f deg (level %d) | keypoints t %.2f %% R %.2f deg\n", n,
                T(2, 3), ea.t_pct, ea.r_deg, a->dense_level, eb.t_pct, eb.r_deg);
    EXPECT_LE(ea.t_pct, 1.0) << "view " << n;
    EXPECT_LE(ea.r_deg, 1.0) << "view " << n;
    sum_with += ea.r_deg;
    sum_without += eb.r_deg;
    ++n;
  }
  EXPECT_LT(sum_with, sum_without);
}

// A distorted lens (k1 -0.25, k2 0.08: ~100 px at the image corners) with the target near a
// corner: the keypoints are undistorted before the homography, so the pose is as good as
// through a pinhole; the same images with the distortion withheld from the locator are worse.
TEST_F(PlanarTargetDense, DistortedLens) {
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.25, 0.08, 0.0, 0.0, 0.0);
  pt::CameraIntrinsics cam;
  cam.K = kK;
  cam.distortion = dist;
  cam.width = 1280;
  cam.height = 720;
  pt::CameraIntrinsics wrong = cam;
  wrong.distortion = cv::Mat(1, 5, CV_64F, cv::Scalar(0.0));  // a new buffer (a MatExpr would zero `dist`)
  auto make = [&](const pt::CameraIntrinsics& c) {
    pt::PlanarTargetLocator::Config cfg;
    cfg.tracking = false;
    auto loc = std::make_unique<pt::PlanarTargetLocator>(cfg, pt::PlanarTargetLocator::Capacity{});
    EXPECT_TRUE(loc->configure_template(tmpl_).has_value());
    EXPECT_TRUE(loc->configure_target(kW, kH, c).has_value());
    return loc;
  };
  auto loc = make(cam), naive = make(wrong);
  const Eigen::Matrix4d views[] = {pose(1.2, 20.0, 30.0, 10.0, 0.45, 0.2), pose(1.0, 35.0, 100.0, -20.0, -0.4, -0.18)};
  int n = 0;
  for (const Eigen::Matrix4d& T : views) {
    const cv::Mat img = render(tmpl_, T, dist, 20 + n);
    auto a = loc->locate(img);
    auto b = naive->locate(img);
    ASSERT_TRUE(a.has_value());
    ASSERT_TRUE(a->found) << "view " << n;
    const Errors ea = errors(a->T_cam_target, T);
    std::printf("distorted view %d: t %.3f %% R %.3f deg, homography RMS %.2f px, dense %d", n, ea.t_pct, ea.r_deg,
                a->homography.homography_rms_px, a->dense_refined ? 1 : 0);
    EXPECT_LE(ea.t_pct, 0.5);
    EXPECT_LE(ea.r_deg, 0.5);
    EXPECT_LT(a->homography.homography_rms_px, 1.5);  // keypoint noise (a distorted fit would not stay within the 2 px inlier gate)
    EXPECT_TRUE(a->dense_refined);
    if (b && b->found) {
      const Errors eb = errors(b->T_cam_target, T);
      std::printf(" | distortion withheld: t %.3f %% R %.3f deg, RMS %.2f px", eb.t_pct, eb.r_deg, b->homography.homography_rms_px);
      EXPECT_GT(eb.t_pct + eb.r_deg, 2.0 * (ea.t_pct + ea.r_deg));
    }
    std::printf("\n");
    ++n;
  }
}
