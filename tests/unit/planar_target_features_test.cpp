// SPDX-License-Identifier: Apache-2.0
// The Fast-Hessian detector on synthetic Gaussian blobs (position and scale known by
// construction) and the Hamming matcher on hand-made descriptors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "edgepose/est/planar_target/binary_matcher.hpp"
#include "edgepose/est/planar_target/fast_hessian.hpp"

namespace pt = edgepose::est::planar_target;

namespace {

// Dark Gaussian blobs of standard deviation sigma on a flat grey background.
cv::Mat blobs(const std::vector<cv::Vec3d>& xys) {
  cv::Mat img(360, 480, CV_64F, cv::Scalar(180.0));
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      for (const cv::Vec3d& b : xys) {
        const double r2 = (x - b[0]) * (x - b[0]) + (y - b[1]) * (y - b[1]);
        img.at<double>(y, x) -= 150.0 * std::exp(-r2 / (2.0 * b[2] * b[2]));
      }
    }
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);
  return out;
}

}  // namespace

// Scale selection with the scale-normalised determinant of the Hessian peaks at the blob's own
// sigma for a Gaussian blob (Lindeberg, IJCV 30(2), 1998, sec. 5); SURF's boxes approximate it,
// so the absolute tolerance is wide (30 %; measured here: 0.74 x sigma with the paper's
// sigma = 1.2 filter / 9 at every scale). What matching needs is covariance: the ratio of the
// scales found equals the ratio of the blobs' sigmas to 10 %. Position: within 1 px.
TEST(PlanarTargetFastHessian, FindsGaussianBlobsAtTheirPositionAndScale) {
  const std::vector<cv::Vec3d> truth = {{120.3, 100.6, 3.0}, {330.7, 140.2, 6.0}, {240.0, 260.5, 10.0}};
  pt::FastHessianConfig config;
  config.threshold = 10.0f;
  pt::FastHessian detector(config, 640, 480);
  std::vector<cv::KeyPoint> kps;
  ASSERT_TRUE(detector.detect(blobs(truth), kps).has_value());
  std::vector<double> found_sigma;
  for (const cv::Vec3d& b : truth) {
    const cv::Point2f centre(static_cast<float>(b[0]), static_cast<float>(b[1]));
    const cv::KeyPoint* best = nullptr;
    for (const cv::KeyPoint& k : kps) {
      if (best == nullptr || cv::norm(k.pt - centre) < cv::norm(best->pt - centre)) best = &k;
    }
    ASSERT_NE(best, nullptr);
    EXPECT_LT(cv::norm(best->pt - centre), 1.0) << "blob sigma " << b[2];
    const double sigma = best->size / 20.0;  // size is 20 sigma (the SURF window)
    std::printf("blob sigma %.1f at (%.1f, %.1f): found sigma %.2f at (%.2f, %.2f)\n", b[2], b[0], b[1], sigma, best->pt.x,
                best->pt.y);
    EXPECT_NEAR(sigma, b[2], 0.3 * b[2]) << "blob at " << b[0] << ", " << b[1];
    found_sigma.push_back(sigma);
    EXPECT_GE(best->angle, 0.0f);
    EXPECT_LT(best->angle, 360.0f);
  }
  ASSERT_EQ(found_sigma.size(), 3u);
  EXPECT_NEAR(found_sigma[1] / found_sigma[0], truth[1][2] / truth[0][2], 0.1 * truth[1][2] / truth[0][2]);
  EXPECT_NEAR(found_sigma[2] / found_sigma[0], truth[2][2] / truth[0][2], 0.1 * truth[2][2] / truth[0][2]);
}

TEST(PlanarTargetFastHessian, FlatImageHasNoKeypointsAndBadInputIsAnError) {
  pt::FastHessian detector({}, 320, 240);
  std::vector<cv::KeyPoint> kps;
  ASSERT_TRUE(detector.detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(77)), kps).has_value());
  EXPECT_TRUE(kps.empty());
  EXPECT_FALSE(detector.detect(cv::Mat(241, 320, CV_8UC1, cv::Scalar(0)), kps).has_value());  // larger than capacity
  EXPECT_FALSE(detector.detect(cv::Mat(24, 32, CV_16UC1, cv::Scalar(0)), kps).has_value());
}

TEST(PlanarTargetMatcher, HammingDistanceCountsDifferingBits) {
  std::uint8_t a[32] = {};
  std::uint8_t b[32] = {};
  EXPECT_EQ(pt::BinaryMatcher::hamming(a, b), 0);
  b[0] = 0xFF;   // 8 bits
  b[31] = 0x01;  // 1 bit
  b[17] = 0xA0;  // 2 bits
  EXPECT_EQ(pt::BinaryMatcher::hamming(a, b), 11);
  std::memset(b, 0xFF, sizeof b);
  EXPECT_EQ(pt::BinaryMatcher::hamming(a, b), 256);
}

TEST(PlanarTargetMatcher, RatioAndCrossChecks) {
  // Train rows: 0 all zero, 1 all ones, 2 half ones; queries: 0 = row 1 with 3 bits flipped
  // (clear winner), 1 = exactly between rows 0 and 2 (ambiguous: the ratio test rejects it).
  cv::Mat train(3, 32, CV_8UC1, cv::Scalar(0));
  train.row(1).setTo(0xFF);
  train(cv::Rect(0, 2, 16, 1)).setTo(0xFF);
  cv::Mat query(2, 32, CV_8UC1, cv::Scalar(0));
  query.row(0).setTo(0xFF);
  query.at<std::uint8_t>(0, 5) = 0xF8;  // 3 bits differ from row 1
  query(cv::Rect(0, 1, 8, 1)).setTo(0xFF);  // 64 bits from row 0, 64 from row 2
  pt::BinaryMatcher matcher(16);
  std::vector<pt::Match> out;
  out.reserve(8);
  pt::MatchConfig config;
  config.max_distance_bits = 100;
  matcher.match(query, train, config, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].query, 0);
  EXPECT_EQ(out[0].train, 1);
  EXPECT_EQ(out[0].distance, 3);
  // Guided: a window that excludes row 1 leaves query 0 without a match.
  const std::vector<cv::KeyPoint> where = {cv::KeyPoint(0, 0, 1), cv::KeyPoint(100, 100, 1), cv::KeyPoint(0, 5, 1)};
  const std::vector<cv::Point2f> predicted = {{1, 1}, {0, 3}};
  matcher.match_guided(query, predicted, train, where, 10.0f, config, out);
  EXPECT_TRUE(std::none_of(out.begin(), out.end(), [](const pt::Match& m) { return m.train == 1; }));
}
