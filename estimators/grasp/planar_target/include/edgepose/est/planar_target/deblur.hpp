// SPDX-License-Identifier: Apache-2.0
/// GaussianDeblur: blind defocus estimate (edge gradient ratio after a known re-blur) and
/// Richardson-Lucy deconvolution with that Gaussian PSF, skipped when the image is sharp.
#pragma once

#include <array>

#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"

namespace edgepose::est::planar_target {

struct DeblurConfig {
  float min_sigma_px = 1.2f;     ///< estimated blur below this: the image counts as sharp (skip)
  float reblur_sigma_px = 1.0f;  ///< the known re-blur of the estimate
  float edge_fraction = 0.02f;   ///< the strongest-gradient share of pixels that votes
  int iterations = 8;            ///< Richardson-Lucy iterations
};

/// Fixed memory: five float planes of the construction size, allocated once.
class GaussianDeblur {
 public:
  GaussianDeblur(const DeblurConfig& config, int max_width, int max_height);

  /// Gaussian blur sigma (px) of an 8-bit grey image, after Zhuo & Sim, "Defocus map estimation
  /// from a single image", Pattern Recognition 44(9), 2011, sec. 2: an edge blurred by sigma,
  /// re-blurred by sigma_r, has gradient ratio R = sqrt(sigma^2 + sigma_r^2) / sigma, so
  /// sigma = sigma_r / sqrt(R^2 - 1); the median over the strongest edges. 0 without edges.
  /// The result includes the optics' own blur (a sharp render measures ~0.7-0.8 px).
  float estimate_sigma(const cv::Mat& grey) noexcept;

  /// Richardson-Lucy (Richardson, JOSA 62(1), 1972; Lucy, AJ 79, 1974) with a Gaussian PSF:
  /// u <- u . G * (d / (G * u)), from u = d. `out`: 8-bit, the input's size (preallocated by the
  /// caller or created here once). Errors: invalid_argument (type, size over capacity).
  /// allocation boundary: cv::GaussianBlur's row buffers.
  core::Status deconvolve(const cv::Mat& grey, float sigma_px, cv::Mat& out) noexcept;

  const DeblurConfig& config() const noexcept { return config_; }

 private:
  DeblurConfig config_;
  int max_width_;
  int max_height_;
  std::array<cv::Mat, 5> planes_;  ///< CV_32F, capacity-sized
  std::array<int, 1024> gradient_hist_{};
  std::array<int, 1000> sigma_hist_{};  ///< 0.01 px bins, 0 .. 10 px
};

}  // namespace edgepose::est::planar_target
