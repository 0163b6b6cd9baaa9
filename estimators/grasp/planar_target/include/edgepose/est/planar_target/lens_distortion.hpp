// SPDX-License-Identifier: Apache-2.0
/// LensDistortion: OpenCV's radial-tangential lens model (k1 k2 p1 p2 [k3 [k4 k5 k6]]) between
/// undistorted and distorted pixel coordinates, allocation-free, for the keypoints and the dense
/// warp (so that the homography is fitted where the pinhole model holds).
#pragma once

#include <array>

#include <opencv2/core.hpp>

namespace edgepose::est::planar_target {

class LensDistortion {
 public:
  LensDistortion() = default;
  /// K and OpenCV's distortion vector (1 x n or n x 1, n = 4, 5, 8 or more; thin-prism and
  /// tilt terms beyond the eighth are ignored). An all-zero vector gives the identity.
  LensDistortion(const cv::Matx33d& K, const cv::Mat& distortion);

  bool identity() const noexcept { return identity_; }
  /// Undistorted pixel -> distorted pixel (the forward model, OpenCV's projectPoints).
  cv::Point2d distort(cv::Point2d undistorted_px) const noexcept;
  /// Distorted pixel -> undistorted pixel: fixed-point iteration as cv::undistortPoints does
  /// (10 steps; enough below ~20 % distortion).
  cv::Point2d undistort(cv::Point2d distorted_px) const noexcept;

 private:
  bool identity_ = true;
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
  std::array<double, 8> k_{};  ///< k1 k2 p1 p2 k3 k4 k5 k6
};

}  // namespace edgepose::est::planar_target
