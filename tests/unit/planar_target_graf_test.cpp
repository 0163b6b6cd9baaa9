// SPDX-License-Identifier: Apache-2.0
// graf1 -> graf3 (Oxford affine-covariant-features set, shipped in Debian's opencv-doc): the
// estimated homography's mean corner error against the set's ground truth H1to3p, ours versus
// plain OpenCV ORB + brute-force Hamming + RANSAC, measured in the same run.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "edgepose/est/planar_target/planar_target.hpp"
#include "planar_target_samples.hpp"

namespace pt = edgepose::est::planar_target;

namespace {

struct Graf {
  cv::Mat img1, img3;
  cv::Matx33d H13;  // ground truth from the data set's authors (H1to3p.xml), not from our code
};

bool load(Graf& g) {
  const std::string dir = edgepose::test::opencv_samples_dir();
  if (dir.empty()) return false;
  g.img1 = cv::imread(dir + "/graf1.png", cv::IMREAD_GRAYSCALE);
  g.img3 = cv::imread(dir + "/graf3.png", cv::IMREAD_GRAYSCALE);
  cv::FileStorage fs(dir + "/H1to3p.xml", cv::FileStorage::READ);
  cv::Mat H;
  fs.getFirstTopLevelNode() >> H;
  if (g.img1.empty() || g.img3.empty() || H.rows != 3) return false;
  g.H13 = cv::Matx33d(H);
  return true;
}

cv::Point2d apply(const cv::Matx33d& H, cv::Point2d p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

// Mean distance between the image-1 corners mapped by H and by the ground truth.
double corner_error_px(const cv::Matx33d& H, const Graf& g) {
  const double w = g.img1.cols, h = g.img1.rows;
  double sum = 0.0;
  for (cv::Point2d c : {cv::Point2d(0, 0), cv::Point2d(w, 0), cv::Point2d(w, h), cv::Point2d(0, h)}) {
    sum += cv::norm(apply(H, c) - apply(g.H13, c));
  }
  return sum / 4.0;
}

// The baseline the issue quotes (2.7 px): ORB 1000 features, cross-checked brute-force Hamming
// matching, findHomography RANSAC (3 px), all OpenCV defaults.
double plain_orb_ransac_error(const Graf& g) {
  auto orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> k1, k3;
  cv::Mat d1, d3;
  orb->detectAndCompute(g.img1, cv::noArray(), k1, d1);
  orb->detectAndCompute(g.img3, cv::noArray(), k3, d3);
  std::vector<cv::DMatch> m;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(d1, d3, m);
  std::vector<cv::Point2f> p1, p3;
  for (const auto& x : m) {
    p1.push_back(k1[static_cast<std::size_t>(x.queryIdx)].pt);
    p3.push_back(k3[static_cast<std::size_t>(x.trainIdx)].pt);
  }
  cv::setRNGSeed(1);
  const cv::Mat H = cv::findHomography(p1, p3, cv::RANSAC, 3.0);
  return H.empty() ? 1e9 : corner_error_px(cv::Matx33d(H), g);
}

double ours_error(const Graf& g, pt::Detector detector, int* inliers, double* ms) {
  pt::PlanarTargetLocator::Config config;
  config.detector = detector;
  config.tracking = false;
  pt::PlanarTargetLocator locator(config, {});
  EXPECT_TRUE(locator.configure_template(g.img1).has_value());
  cv::setRNGSeed(1);
  const auto t0 = std::chrono::steady_clock::now();
  auto est = locator.locate_homography(g.img3);
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(est.has_value());
  if (!est || !est->found) return 1e9;
  *inliers = est->inliers;
  return corner_error_px(est->H_image_template, g);
}

}  // namespace

TEST(PlanarTargetGraf, CornerErrorBelowPlainOrbRansac) {
  Graf g;
  if (!load(g)) GTEST_SKIP() << "*** graf1/graf3 unavailable: fetch_opencv_samples.sh could not get opencv-doc ***";
  const double baseline = plain_orb_ransac_error(g);
  int inl_fh = 0, inl_orb = 0;
  double ms_fh = 0, ms_orb = 0;
  const double fh = ours_error(g, pt::Detector::fast_hessian, &inl_fh, &ms_fh);
  const double orb = ours_error(g, pt::Detector::orb, &inl_orb, &ms_orb);
  std::printf("graf1->graf3 mean corner error: plain ORB+RANSAC %.2f px | ours fast-hessian %.2f px (%d inliers, %.1f ms)"
              " | ours orb %.2f px (%d inliers, %.1f ms)\n", baseline, fh, inl_fh, ms_fh, orb, inl_orb, ms_orb);
  EXPECT_LT(fh, baseline);
  EXPECT_LT(fh, 2.7);  // the figure for the baseline
  EXPECT_LT(orb, baseline);
}
