// SPDX-License-Identifier: Apache-2.0
// Deblurring: the blind blur estimate against blurs applied here with cv::GaussianBlur (the
// truth), and the gain of Richardson-Lucy for the locator on blurred rendered views of graf1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/deblur.hpp"
#include "edgepose/est/planar_target/planar_target.hpp"
#include "planar_target_samples.hpp"

namespace pt = edgepose::est::planar_target;

namespace {

const cv::Matx33d kK(900, 0, 640, 0, 900, 360, 0, 0, 1);

// graf1 as a 0.8 x 0.64 m target `distance_m` ahead, tilted 20 deg, plus sensor noise (sigma 2).
cv::Mat view(const cv::Mat& tmpl, double distance_m, double blur_sigma_px, std::uint64_t seed) {
  const double a = 20.0 * M_PI / 180.0;
  const cv::Matx33d Rt(1, 0, 0.05, 0, std::cos(a), 0.0, 0, std::sin(a), distance_m);
  const cv::Matx33d S(0.001, 0, -0.4, 0, 0.001, -0.32, 0, 0, 1);
  cv::Mat img(720, 1280, CV_8UC1, cv::Scalar(120));
  cv::warpPerspective(tmpl, img, kK * Rt * S, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  if (blur_sigma_px > 0.0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur_sigma_px);
  cv::Mat noise(img.size(), CV_16SC1);
  cv::RNG(seed).fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::Mat out;
  cv::add(img, noise, out, cv::noArray(), CV_8U);
  return out;
}

class PlanarTargetDeblur : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = edgepose::test::opencv_samples_dir();
    if (dir.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable: fetch_opencv_samples.sh could not get opencv-doc ***";
    tmpl_ = cv::imread(dir + "/graf1.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(tmpl_.empty());
  }
  cv::Mat tmpl_;
};

}  // namespace

// Blurs compose in quadrature: the estimate of a view blurred by s should be
// sqrt(s^2 + s0^2), s0 being what the sharp render measures (its interpolation and the Sobel
// operator's own width). 15 % tolerance; the sharp view must fall under the skip threshold.
TEST_F(PlanarTargetDeblur, BlurEstimateFollowsTheAppliedBlur) {
  pt::GaussianDeblur deblur({}, 1280, 720);
  const float s0 = deblur.estimate_sigma(view(tmpl_, 1.5, 0.0, 1));
  EXPECT_LT(s0, deblur.config().min_sigma_px);
  for (double s : {1.5, 2.0, 2.5}) {
    const float est = deblur.estimate_sigma(view(tmpl_, 1.5, s, 2));
    const double expected = std::sqrt(s * s + s0 * s0);
    std::printf("blur %.1f px: estimated %.2f px (expected %.2f with the sharp view's %.2f)\n", s, est, expected, s0);
    EXPECT_NEAR(est, expected, 0.15 * expected);
  }
  EXPECT_EQ(deblur.estimate_sigma(cv::Mat(100, 100, CV_8UC1, cv::Scalar(9))), 0.0f);  // no edges
}

TEST_F(PlanarTargetDeblur, RichardsonLucyRecoversInliersOnBlurredViews) {
  pt::CameraIntrinsics cam;
  cam.K = kK;
  cam.width = 1280;
  cam.height = 720;
  for (pt::Detector detector : {pt::Detector::fast_hessian, pt::Detector::orb}) {
    int plain_total = 0;
    int deblurred_total = 0;
    for (double blur : {2.5, 3.5}) {
      const cv::Mat img = view(tmpl_, 2.5, blur, 3);
      int inliers[2] = {0, 0};
      for (int on = 0; on < 2; ++on) {
        pt::PlanarTargetLocator::Config config;
        config.detector = detector;
        config.tracking = false;
        if (on) config.preprocess.deblur = pt::Deblur::richardson_lucy;
        pt::PlanarTargetLocator locator(config, {});
        ASSERT_TRUE(locator.configure_template(tmpl_).has_value());
        ASSERT_TRUE(locator.configure_target(0.8, 0.64, cam).has_value());
        auto r = locator.locate(img);
        ASSERT_TRUE(r.has_value());
        if (on) {
          EXPECT_TRUE(r->homography.deblurred);
        }
        ASSERT_TRUE(r->found) << "blur " << blur << (on ? " deblurred" : " plain");
        const double dz = std::abs(r->T_cam_target(2, 3) - 2.5) / 2.5;
        std::printf("%-12s blur %.1f px%s: %d inliers, z error %.2f %%\n", detector == pt::Detector::orb ? "orb" : "fast-hessian",
                    blur, on ? " + Richardson-Lucy" : "                  ", r->homography.inliers, 100.0 * dz);
        inliers[on] = r->homography.inliers;
      }
      plain_total += inliers[0];
      deblurred_total += inliers[1];
    }
    EXPECT_GT(deblurred_total, plain_total * 13 / 10) << "deblurring should add at least 30 % inliers";
  }
  // A sharp view is left alone.
  pt::PlanarTargetLocator::Config config;
  config.preprocess.deblur = pt::Deblur::richardson_lucy;
  pt::PlanarTargetLocator locator(config, {});
  ASSERT_TRUE(locator.configure_template(tmpl_).has_value());
  auto r = locator.locate_homography(view(tmpl_, 1.5, 0.0, 4));
  ASSERT_TRUE(r && r->found);
  EXPECT_FALSE(r->deblurred);
  // Wiener is not built: a clear refusal, not a silent fallback.
  config.preprocess.deblur = pt::Deblur::wiener;
  pt::PlanarTargetLocator wiener(config, {});
  EXPECT_EQ(wiener.configure_template(tmpl_).error().code, edgepose::core::Errc::unsupported);
}
