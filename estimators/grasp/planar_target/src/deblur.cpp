// SPDX-License-Identifier: Apache-2.0
// Blind Gaussian defocus estimate and Richardson-Lucy deconvolution (OpenCV filters inside).
#include "edgepose/est/planar_target/deblur.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "deblur";
// A continuous header over the start of a capacity-sized plane: unlike a ROI view, OpenCV's
// filters cannot reach past it into stale pixels of an earlier, larger image.
cv::Mat head(const cv::Mat& plane, int rows, int cols) { return cv::Mat(rows, cols, plane.type(), plane.data); }
constexpr int kBorder = cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED;
}

GaussianDeblur::GaussianDeblur(const DeblurConfig& config, int max_width, int max_height)
    : config_(config), max_width_(max_width), max_height_(max_height) {
  for (cv::Mat& p : planes_) p.create(max_height, max_width, CV_32F);
}

float GaussianDeblur::estimate_sigma(const cv::Mat& grey) noexcept {
  if (grey.type() != CV_8UC1 || grey.cols > max_width_ || grey.rows > max_height_ || grey.empty()) return 0.0f;
  const int h = grey.rows, w = grey.cols;
  cv::Mat g = head(planes_[0], h, w), gx = head(planes_[1], h, w), gy = head(planes_[2], h, w);
  cv::Mat m1 = head(planes_[3], h, w), m2 = head(planes_[4], h, w);
  try {
    grey.convertTo(g, CV_32F);
    cv::Sobel(g, gx, CV_32F, 1, 0, 3, 1.0, 0.0, kBorder);
    cv::Sobel(g, gy, CV_32F, 0, 1, 3, 1.0, 0.0, kBorder);
    cv::magnitude(gx, gy, m1);
    cv::GaussianBlur(g, g, cv::Size(0, 0), config_.reblur_sigma_px, 0.0, kBorder);  // allocation boundary
    cv::Sobel(g, gx, CV_32F, 1, 0, 3, 1.0, 0.0, kBorder);
    cv::Sobel(g, gy, CV_32F, 0, 1, 3, 1.0, 0.0, kBorder);
    cv::magnitude(gx, gy, m2);
  } catch (const cv::Exception&) {
    return 0.0f;
  }
  double max_grad = 0.0;
  cv::minMaxLoc(m1, nullptr, &max_grad);
  if (max_grad <= 0.0) return 0.0f;
  // The edge threshold: the (1 - edge_fraction) quantile of |grad|, from a histogram.
  gradient_hist_.fill(0);
  const double to_bin = static_cast<double>(gradient_hist_.size() - 1) / max_grad;
  for (int y = 0; y < m1.rows; ++y) {
    const float* a = m1.ptr<float>(y);
    for (int x = 0; x < m1.cols; ++x) ++gradient_hist_[static_cast<std::size_t>(a[x] * to_bin)];
  }
  const auto want = static_cast<long>(config_.edge_fraction * static_cast<float>(m1.total()));
  long above = 0;
  std::size_t bin = gradient_hist_.size();
  while (bin > 1 && above < want) above += gradient_hist_[--bin];
  const float threshold = static_cast<float>(static_cast<double>(bin) / to_bin);
  sigma_hist_.fill(0);
  long votes = 0;
  const double sr = config_.reblur_sigma_px;
  for (int y = 0; y < m1.rows; ++y) {
    const float* a = m1.ptr<float>(y);
    const float* b = m2.ptr<float>(y);
    for (int x = 0; x < m1.cols; ++x) {
      if (a[x] < threshold || b[x] <= 0.0f) continue;
      const double R = static_cast<double>(a[x]) / b[x];
      if (R <= 1.01) continue;
      const double s = sr / std::sqrt(R * R - 1.0);
      ++sigma_hist_[std::min<std::size_t>(sigma_hist_.size() - 1, static_cast<std::size_t>(s * 100.0))];
      ++votes;
    }
  }
  if (votes == 0) return 0.0f;
  long seen = 0;
  for (std::size_t i = 0; i < sigma_hist_.size(); ++i) {
    seen += sigma_hist_[i];
    if (2 * seen >= votes) return static_cast<float>((static_cast<double>(i) + 0.5) / 100.0);
  }
  return 10.0f;
}

core::Status GaussianDeblur::deconvolve(const cv::Mat& grey, float sigma_px, cv::Mat& out) noexcept {
  if (grey.type() != CV_8UC1 || grey.cols > max_width_ || grey.rows > max_height_) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "expected 8-bit grey within capacity"));
  }
  const int h = grey.rows, w = grey.cols;
  cv::Mat d = head(planes_[0], h, w), u = head(planes_[1], h, w), blurred = head(planes_[2], h, w);
  cv::Mat ratio = head(planes_[3], h, w);
  try {
    grey.convertTo(d, CV_32F, 1.0, 1.0);  // +1: no division by zero on black
    d.copyTo(u);
    for (int i = 0; i < config_.iterations; ++i) {
      cv::GaussianBlur(u, blurred, cv::Size(0, 0), sigma_px, 0.0, kBorder);  // allocation boundary
      cv::divide(d, blurred, ratio);
      cv::GaussianBlur(ratio, blurred, cv::Size(0, 0), sigma_px, 0.0, kBorder);  // G symmetric: G^T = G
      cv::multiply(u, blurred, u);
    }
    out.create(grey.rows, grey.cols, CV_8UC1);
    u.convertTo(out, CV_8U, 1.0, -1.0);
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "OpenCV: %s", e.msg.c_str()));
  }
  return {};
}

}  // namespace edgepose::est::planar_target
