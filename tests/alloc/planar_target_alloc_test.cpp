// SPDX-License-Identifier: Apache-2.0
// Fixed memory in the planar-target code written here: after warm-up, FastHessian::detect and
// both BinaryMatcher passes allocate nothing. The whole locate() also runs OpenCV (ORB's
// pyramid, USAC, PnP), which allocates inside: that count is printed, and expected non-zero,
// which also shows the counter sees this pipeline's allocations.
#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "alloc_counter.hpp"
#include "edgepose/est/planar_target/binary_matcher.hpp"
#include "edgepose/est/planar_target/dense_homography.hpp"
#include "edgepose/est/planar_target/lens_distortion.hpp"
#include "edgepose/est/planar_target/fast_hessian.hpp"
#include "edgepose/est/planar_target/planar_target.hpp"

namespace pt = edgepose::est::planar_target;

namespace edgepose::test {
namespace {

// A textured synthetic scene: random rectangles and discs (seeded), 640 x 480.
cv::Mat scene(std::uint64_t seed) {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(128));
  cv::RNG rng(seed);
  for (int i = 0; i < 300; ++i) {
    const cv::Point c(rng.uniform(0, 640), rng.uniform(0, 480));
    const int r = rng.uniform(3, 30);
    if (i % 2 == 0) {
      cv::circle(img, c, r, cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
    } else {
      cv::rectangle(img, cv::Rect(c, cv::Size(r, 2 * r)), cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
    }
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

TEST(PlanarTargetAlloc, DetectorAndMatcherAllocateNothingAfterWarmup) {
  const cv::Mat a = scene(1), b = scene(2);
  pt::FastHessian detector({}, 640, 480);
  std::vector<cv::KeyPoint> ka, kb;
  ka.reserve(1500);
  kb.reserve(1500);
  auto orb = cv::ORB::create(1500);
  cv::Mat da, db;
  ASSERT_TRUE(detector.detect(a, ka).has_value());
  ASSERT_TRUE(detector.detect(b, kb).has_value());
  ASSERT_GT(ka.size(), 100u);
  orb->compute(a, ka, da);  // describing is OpenCV's (allocation boundary), outside the scope
  orb->compute(b, kb, db);
  pt::BinaryMatcher matcher(1500);
  std::vector<pt::Match> matches;
  matches.reserve(1500);
  std::vector<cv::Point2f> predicted;
  for (const cv::KeyPoint& k : ka) predicted.push_back(k.pt);
  matcher.match(da, db, {}, matches);
  matcher.match_guided(da, predicted, db, kb, 10.0f, {}, matches);
  {
    AllocationScope scope;
    for (int i = 0; i < 5; ++i) {
      ASSERT_TRUE(detector.detect(i % 2 ? a : b, i % 2 ? ka : kb).has_value());
    }
    EXPECT_EQ(scope.counted().total(), 0U) << "detect: news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  }
  {
    AllocationScope scope;
    for (int i = 0; i < 5; ++i) {
      matcher.match(da, db, {}, matches);
      matcher.match_guided(da, predicted, db, kb, 10.0f, {}, matches);
    }
    EXPECT_EQ(scope.counted().total(), 0U) << "match: news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  }
  EXPECT_FALSE(matches.empty());
}

// The photometric refinement and the lens model after configure(): nothing (without the coarse
// level, whose cv::resize is an allocation boundary; with it, only OpenCV's row buffers).
TEST(PlanarTargetAlloc, DenseRefinementAllocatesNothing) {
  const cv::Mat tmpl = scene(4)(cv::Rect(100, 80, 400, 300)).clone();
  cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(90));
  cv::Mat shrunk;
  cv::resize(tmpl, shrunk, cv::Size(200, 150), 0, 0, cv::INTER_AREA);
  shrunk.copyTo(frame(cv::Rect(150, 120, 200, 150)));
  pt::DenseAlignConfig config;
  config.coarse_iterations = 0;
  pt::DenseHomography dense(config, 640, 480);
  ASSERT_TRUE(dense.configure(tmpl).has_value());
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.1, 0.01, 0.0, 0.0, 0.0);
  const pt::LensDistortion none, lens(cv::Matx33d(600, 0, 320, 0, 600, 240, 0, 0, 1), dist);
  // Template px -> frame px: scale 0.5 and the paste offset, one px off to give it work.
  const cv::Matx33d H(0.5, 0, 151.0, 0, 0.5, 119.5, 0, 0, 1);
  ASSERT_TRUE(dense.refine(frame, H, none).accepted);  // warm-up
  {
    AllocationScope scope;
    int accepted = 0;
    for (int i = 0; i < 5; ++i) accepted += dense.refine(frame, H, none).accepted ? 1 : 0;
    cv::Point2d p(10, 10);
    for (int i = 0; i < 100; ++i) p = lens.undistort(lens.distort(p));
    EXPECT_EQ(scope.counted().total(), 0U) << "refine: news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
    EXPECT_EQ(accepted, 5);
  }
}

TEST(PlanarTargetAlloc, WholeLocateAllocatesInsideOpenCV) {
  const cv::Mat tmpl = scene(3)(cv::Rect(100, 80, 400, 300)).clone();
  cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(90));
  tmpl.copyTo(frame(cv::Rect(120, 90, 400, 300)));
  pt::CameraIntrinsics cam;
  cam.K = cv::Matx33d(600, 0, 320, 0, 600, 240, 0, 0, 1);
  cam.width = 640;
  cam.height = 480;
  pt::PlanarTargetLocator::Capacity capacity;
  capacity.max_width = 640;
  capacity.max_height = 480;
  pt::PlanarTargetLocator locator(pt::PlanarTargetLocator::Config{}, capacity);
  ASSERT_TRUE(locator.configure_template(tmpl).has_value());
  ASSERT_TRUE(locator.configure_target(0.4, 0.3, cam).has_value());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(locator.locate(frame)->found);
  AllocationScope scope(false);
  auto r = locator.locate(frame);
  ASSERT_TRUE(r && r->found);
  std::printf("one tracked locate(): %llu allocations, at the marked OpenCV boundaries (ORB, USAC, PnP)\n",
              static_cast<unsigned long long>(scope.counted().total()));
  EXPECT_GT(scope.counted().total(), 0U);
}

}  // namespace
}  // namespace edgepose::test
