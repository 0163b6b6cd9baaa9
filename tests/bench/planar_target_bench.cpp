// SPDX-License-Identifier: Apache-2.0
// Per-frame time of the planar target locator on a 1280 x 720 view of graf1 (0.8 x 0.64 m at
// 1.5 m, tilted 20 deg), one OpenCV thread, both detectors, from scratch and tracking, beside
// plain OpenCV (ORB 1000, cross-checked brute force, RANSAC, IPPE). Label bench: numbers only.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/planar_target.hpp"
#include "planar_target_bench_env.hpp"
#include "planar_target_samples.hpp"

namespace pt = edgepose::est::planar_target;
using Clock = std::chrono::steady_clock;

namespace {
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
// EDGEPOSE_BENCH_FRAMES=n: frames per row (default 31).
const int kFrames = std::getenv("EDGEPOSE_BENCH_FRAMES") ? std::atoi(std::getenv("EDGEPOSE_BENCH_FRAMES")) : 31;
// EDGEPOSE_BENCH_DETECTOR=orb|fast-hessian and EDGEPOSE_BENCH_MODE=scratch|tracking: one row
// alone (for perf record); unset: all.
bool selected(const char* var, const char* value) {
  const char* v = std::getenv(var);
  return v == nullptr || std::string(v) == value;
}
}  // namespace

TEST(PlanarTargetBench, FrameTimes1280x720) {
  const std::string dir = edgepose::test::opencv_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable ***";
  cv::setNumThreads(1);
  const cv::Mat tmpl = cv::imread(dir + "/graf1.png", cv::IMREAD_GRAYSCALE);
  const cv::Matx33d K(900, 0, 640, 0, 900, 360, 0, 0, 1);
  const double a = 20.0 * M_PI / 180.0;
  const cv::Matx33d Rt(1, 0, 0.05, 0, std::cos(a), 0.0, 0, std::sin(a), 1.5);
  const cv::Matx33d S(0.001, 0, -0.4, 0, 0.001, -0.32, 0, 0, 1);
  cv::Mat img(720, 1280, CV_8UC1, cv::Scalar(120));
  cv::warpPerspective(tmpl, img, K * Rt * S, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  pt::CameraIntrinsics cam;
  cam.K = K;
  cam.width = 1280;
  cam.height = 720;
  for (pt::Detector det : {pt::Detector::fast_hessian, pt::Detector::orb}) {
    std::vector<double> scratch, track;
    if (!selected("EDGEPOSE_BENCH_DETECTOR", det == pt::Detector::orb ? "orb" : "fast-hessian")) continue;
    for (bool tracking : {false, true}) {
      if (!selected("EDGEPOSE_BENCH_MODE", tracking ? "tracking" : "scratch")) {
        (tracking ? track : scratch).push_back(0.0);
        continue;
      }
      pt::PlanarTargetLocator::Config c;
      c.detector = det;
      c.tracking = tracking;
      apply_env(c);
      pt::PlanarTargetLocator loc(c, {});
      ASSERT_TRUE(loc.configure_template(tmpl).has_value());
      ASSERT_TRUE(loc.configure_target(0.8, 0.64, cam).has_value());
      ASSERT_TRUE(loc.locate(img)->found);  // warm-up
      for (int i = 0; i < kFrames; ++i) {
        const auto t0 = Clock::now();
        auto r = loc.locate(img);
        (tracking ? track : scratch).push_back(ms_since(t0));
        ASSERT_TRUE(r && r->found);
        EXPECT_EQ(r->homography.tracked, tracking);
      }
    }
    std::printf("%-12s from scratch %.1f ms, tracking %.1f ms (median of %d, one thread)\n",
                det == pt::Detector::orb ? "orb" : "fast-hessian", median(scratch), median(track), kFrames);
  }
  if (std::getenv("EDGEPOSE_BENCH_DETECTOR") || std::getenv("EDGEPOSE_BENCH_MODE")) return;
  // Deblurring on a view blurred by sigma 2.5 px (fast-hessian), from scratch and tracking.
  cv::Mat blurred;
  cv::GaussianBlur(img, blurred, cv::Size(0, 0), 2.5);
  {
    std::vector<double> scratch, track;
    for (bool tracking : {false, true}) {
      pt::PlanarTargetLocator::Config c;
      c.tracking = tracking;
      c.preprocess.deblur = pt::Deblur::richardson_lucy;
      pt::PlanarTargetLocator loc(c, {});
      ASSERT_TRUE(loc.configure_template(tmpl).has_value());
      ASSERT_TRUE(loc.configure_target(0.8, 0.64, cam).has_value());
      ASSERT_TRUE(loc.locate(blurred)->found);
      for (int i = 0; i < kFrames; ++i) {
        const auto t0 = Clock::now();
        auto r = loc.locate(blurred);
        (tracking ? track : scratch).push_back(ms_since(t0));
        ASSERT_TRUE(r && r->found && r->homography.deblurred);
      }
    }
    std::printf("%-12s from scratch %.1f ms, tracking %.1f ms (fast-hessian + Richardson-Lucy, blur 2.5 px)\n", "deblur",
                median(scratch), median(track));
  }
  auto orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> kt;
  cv::Mat dt;
  orb->detectAndCompute(tmpl, cv::noArray(), kt, dt);
  std::vector<double> plain;
  for (int i = 0; i < kFrames; ++i) {
    const auto t0 = Clock::now();
    std::vector<cv::KeyPoint> ki;
    cv::Mat di;
    orb->detectAndCompute(img, cv::noArray(), ki, di);
    std::vector<cv::DMatch> m;
    cv::BFMatcher(cv::NORM_HAMMING, true).match(dt, di, m);
    std::vector<cv::Point2f> p1, p2;
    for (const auto& x : m) {
      p1.push_back(kt[static_cast<std::size_t>(x.queryIdx)].pt);
      p2.push_back(ki[static_cast<std::size_t>(x.trainIdx)].pt);
    }
    std::vector<unsigned char> mask;
    cv::findHomography(p1, p2, cv::RANSAC, 3.0, mask);
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> q;
    for (std::size_t k = 0; k < p1.size(); ++k) {
      if (mask[k]) {
        o.emplace_back((p1[k].x - 400.0f) * 0.001f, (p1[k].y - 320.0f) * 0.001f, 0.0f);
        q.push_back(p2[k]);
      }
    }
    cv::Mat rv, tv;
    cv::solvePnP(o, q, K, cv::noArray(), rv, tv, false, cv::SOLVEPNP_IPPE);
    plain.push_back(ms_since(t0));
  }
  std::printf("%-12s from scratch %.1f ms (plain OpenCV ORB + BF + RANSAC + IPPE)\n", "opencv", median(plain));
}
