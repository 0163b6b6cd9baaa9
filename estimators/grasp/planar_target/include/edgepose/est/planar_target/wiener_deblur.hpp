// SPDX-License-Identifier: Apache-2.0
/// WienerDeblur: blind blur-kernel estimate (linear motion from the cepstrum's negative peak,
/// else Gaussian defocus) and Wiener deconvolution in the Fourier domain, skipped when sharp.
#pragma once

#include <array>

#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"
#include "edgepose/est/planar_target/deblur.hpp"

namespace edgepose::est::planar_target {

struct WienerConfig {
  float min_motion_px = 3.0f;      ///< shorter motion blur counts as sharp
  float max_motion_px = 40.0f;     ///< the cepstrum is searched out to this length
  /// The cepstral peak, in robust sigmas below its ring (unit test: sharp graf views 4.4-8.2,
  /// motion blurs of 6-12 px 12.3-20.4).
  float min_peak_score = 10.0f;
  float noise_to_signal = 0.01f;   ///< Wiener's K = S_noise / S_image, constant over frequency
  int block_px = 128;              ///< power-spectrum blocks averaged for the estimate (Welch)
  int blocks = 16;                 ///< the most textured blocks that vote
};

/// The blur the estimate found. kind none: sharp, nothing to do.
struct BlurKernel {
  enum class Kind : std::uint8_t { none, motion, gaussian } kind = Kind::none;
  float length_px = 0.0f;   ///< motion: the blur's length
  float angle_deg = 0.0f;   ///< motion: its direction in the image (x right, y down)
  float sigma_px = 0.0f;    ///< gaussian: the defocus sigma (GaussianDeblur's estimate)
};

/// Fixed memory: the Fourier planes are sized for the largest image (+ border) at construction.
class WienerDeblur {
 public:
  WienerDeblur(const WienerConfig& config, const DeblurConfig& gaussian, int max_width, int max_height);

  /// Linear motion blur from the cepstrum (Rom, IEEE Trans. Inf. Theory 21(2), 1975; applied to
  /// blur identification after Cannon, IEEE TASSP 24(1), 1976): a box of length L along theta
  /// has spectral zeros every 1/L along theta, so log|G| of the block-averaged power spectrum has
  /// a periodic ripple whose inverse transform shows a deep negative peak at (L cos theta,
  /// L sin theta). Without such a peak: Gaussian defocus of GaussianDeblur::estimate_sigma if it
  /// reaches DeblurConfig::min_sigma_px, else none. The `blocks` most textured blocks vote
  /// (Welch average); the peak is scored by its radial second difference against its ring.
  BlurKernel estimate(const cv::Mat& grey) noexcept;

  /// Wiener deconvolution F = conj(H) G / (|H|^2 + K) on the image padded by reflection (so the
  /// DFT's periodic borders do not ring into it). `out`: 8-bit, the input's size.
  /// Errors: invalid_argument (type, size over capacity, kernel none).
  /// allocation boundary: cv::dft / cv::mulSpectrums scratch.
  core::Status deconvolve(const cv::Mat& grey, const BlurKernel& kernel, cv::Mat& out) noexcept;

  const WienerConfig& config() const noexcept { return config_; }
  /// The last estimate's best cepstral score (robust sigmas), for diagnostics.
  float last_score() const noexcept { return last_score_; }

 private:
  void make_psf(const BlurKernel& kernel, int rows, int cols) noexcept;

  WienerConfig config_;
  GaussianDeblur gaussian_;  ///< the defocus estimate
  int max_width_;
  int max_height_;
  int border_;
  cv::Mat image_;     ///< CV_32F, padded capacity (DFT-friendly size)
  cv::Mat psf_;       ///< CV_32F, same
  cv::Mat image_f_;   ///< CV_32FC2 spectra
  cv::Mat psf_f_;
  cv::Mat block_;     ///< CV_32F block_px^2: the estimate's block, then the cepstrum
  cv::Mat block_f_;   ///< CV_32FC2
  cv::Mat power_;     ///< CV_32F: the averaged power spectrum
  cv::Mat hann_;      ///< CV_32F window
  cv::Mat smooth_;    ///< CV_32F: the cepstrum's low-pass
  static constexpr std::size_t kDirections = 180;  ///< 1 deg steps over the half plane
  std::array<float, kDirections> ring_{};  ///< one cepstral ring, radial second differences
  std::array<float, kDirections> dev_{};
  float last_score_ = 0.0f;
  struct Texture {
    float sd;
    int index;
  };
  std::array<Texture, 1024> texture_{};  ///< candidate blocks (1920 x 1080: 29 x 16 = 464)
};

}  // namespace edgepose::est::planar_target
