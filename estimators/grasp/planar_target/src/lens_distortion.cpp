// SPDX-License-Identifier: Apache-2.0
// OpenCV's radial-tangential model (calib3d docs, "Camera Calibration and 3D Reconstruction":
// x'' = x' (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6) + 2 p1 x'y' + p2 (r^2 + 2 x'^2), ...).
#include "edgepose/est/planar_target/lens_distortion.hpp"

#include <algorithm>

namespace edgepose::est::planar_target {

LensDistortion::LensDistortion(const cv::Matx33d& K, const cv::Mat& distortion)
    : fx_(K(0, 0)), fy_(K(1, 1)), cx_(K(0, 2)), cy_(K(1, 2)) {
  cv::Mat d;
  if (!distortion.empty()) distortion.reshape(1, 1).convertTo(d, CV_64F);
  const int n = std::min(8, d.empty() ? 0 : d.cols);
  for (int i = 0; i < n; ++i) k_[static_cast<std::size_t>(i)] = d.at<double>(0, i);
  identity_ = std::all_of(k_.begin(), k_.end(), [](double v) { return v == 0.0; });
}

cv::Point2d LensDistortion::distort(cv::Point2d p) const noexcept {
  if (identity_) return p;
  const double x = (p.x - cx_) / fx_, y = (p.y - cy_) / fy_;
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1.0 + k_[0] * r2 + k_[1] * r4 + k_[4] * r6) / (1.0 + k_[5] * r2 + k_[6] * r4 + k_[7] * r6);
  const double xd = x * radial + 2.0 * k_[2] * x * y + k_[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + k_[2] * (r2 + 2.0 * y * y) + 2.0 * k_[3] * x * y;
  return {xd * fx_ + cx_, yd * fy_ + cy_};
}

cv::Point2d LensDistortion::undistort(cv::Point2d p) const noexcept {
  if (identity_) return p;
  const double xd = (p.x - cx_) / fx_, yd = (p.y - cy_) / fy_;
  double x = xd, y = yd;
  for (int it = 0; it < 10; ++it) {
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double inv = (1.0 + k_[5] * r2 + k_[6] * r4 + k_[7] * r6) / (1.0 + k_[0] * r2 + k_[1] * r4 + k_[4] * r6);
    const double dx = 2.0 * k_[2] * x * y + k_[3] * (r2 + 2.0 * x * x);
    const double dy = k_[2] * (r2 + 2.0 * y * y) + 2.0 * k_[3] * x * y;
    x = (xd - dx) * inv;
    y = (yd - dy) * inv;
  }
  return {x * fx_ + cx_, y * fy_ + cy_};
}

}  // namespace edgepose::est::planar_target
