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
