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
  // ... and so by the Wiener option.
  config.preprocess.deblur = pt::Deblur::wiener;
  pt::PlanarTargetLocator wiener(config, {});
  ASSERT_TRUE(wiener.configure_template(tmpl_).has_value());
  auto w = wiener.locate_homography(view(tmpl_, 1.5, 0.0, 4));
  ASSERT_TRUE(w.has_value());
  ASSERT_TRUE(w->found) << "motion " << w->motion_blur_px << " px, sigma " << w->blur_sigma_px << ", deblurred "
                        << w->deblurred << ", " << w->inliers << " inliers";
  EXPECT_FALSE(w->deblurred);
}

namespace {
// Linear motion blur of `length` px along `angle_deg`, built here (not by the code under test):
// the segment sampled every 1/8 px with bilinear weights into a kernel of unit sum.
cv::Mat motion_blur(const cv::Mat& img, double length, double angle_deg) {
  const int half = static_cast<int>(std::ceil(length / 2)) + 2;
  cv::Mat k = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
  const int n = static_cast<int>(length * 8);
  const double a = angle_deg * M_PI / 180.0;
  for (int i = 0; i < n; ++i) {
    const double t = length * ((i + 0.5) / n - 0.5);
    const double x = half + t * std::cos(a), y = half + t * std::sin(a);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    const float w = 1.0f / static_cast<float>(n);
    k.at<float>(y0, x0) += (1 - fx) * (1 - fy) * w;
    k.at<float>(y0, x0 + 1) += fx * (1 - fy) * w;
    k.at<float>(y0 + 1, x0) += (1 - fx) * fy * w;
    k.at<float>(y0 + 1, x0 + 1) += fx * fy * w;
  }
  cv::Mat out;
  cv::filter2D(img, out, -1, k, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  return out;
}
double angle_gap_deg(double a, double b) {  // directions mod 180
  const double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}
}  // namespace

// The cepstral motion estimate against motion blurs applied here: length within 1.5 px,
// direction within 8 deg; a sharp view gives none, a Gaussian blur a Gaussian kernel.
TEST_F(PlanarTargetDeblur, MotionEstimateFindsLengthAndDirection) {
  pt::WienerDeblur wiener({}, {}, 1280, 720);
  const cv::Mat sharp = view(tmpl_, 1.2, 0.0, 3);
  for (double d : {0.9, 1.2, 1.5, 2.0, 2.5, 3.5}) {
    const pt::BlurKernel k = wiener.estimate(view(tmpl_, d, 0.0, 3));
    std::printf("sharp view at %.1f m: cepstral score %.1f\n", d, wiener.last_score());
    EXPECT_EQ(k.kind, pt::BlurKernel::Kind::none) << d << " m: " << k.length_px << " px";
  }
  EXPECT_EQ(wiener.estimate(view(tmpl_, 1.2, 2.5, 3)).kind, pt::BlurKernel::Kind::gaussian) << "score " << wiener.last_score();
  for (auto [len, ang] : {std::pair{9.0, 0.0}, {9.0, 30.0}, {12.0, 100.0}, {6.0, 135.0}}) {
    cv::Mat blurred = motion_blur(view(tmpl_, 1.2, 0.0, 0), len, ang);
    cv::Mat noise(blurred.size(), CV_16SC1);
    cv::RNG(5).fill(noise, cv::RNG::NORMAL, 0, 2);
    cv::add(blurred, noise, blurred, cv::noArray(), CV_8U);
    const pt::BlurKernel k = wiener.estimate(blurred);
    std::printf("motion %.0f px at %.0f deg: estimated kind %d, %.1f px at %.1f deg (score %.1f)\n", len, ang,
                static_cast<int>(k.kind), k.length_px, k.angle_deg, wiener.last_score());
    EXPECT_EQ(k.kind, pt::BlurKernel::Kind::motion);
    EXPECT_NEAR(k.length_px, len, 1.5);
    EXPECT_LT(angle_gap_deg(k.angle_deg, ang), 8.0);
    // Deconvolution brings the image closer to the sharp one (RMS over the target's interior).
    cv::Mat out;
    ASSERT_TRUE(wiener.deconvolve(blurred, k, out).has_value());
    const cv::Rect inner(400, 200, 480, 320);
    const double before = cv::norm(blurred(inner), sharp(inner), cv::NORM_L2) / std::sqrt(inner.area());
    const double after = cv::norm(out(inner), sharp(inner), cv::NORM_L2) / std::sqrt(inner.area());
    std::printf("  RMS to the sharp view: blurred %.1f, Wiener %.1f grey levels\n", before, after);
    EXPECT_LT(after, 0.9 * before);
  }
}
