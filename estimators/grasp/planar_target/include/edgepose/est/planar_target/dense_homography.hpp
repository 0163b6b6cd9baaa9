// SPDX-License-Identifier: Apache-2.0
/// DenseHomography: photometric refinement of a template -> image homography by inverse-
/// compositional Lucas-Kanade over the template's high-gradient pixels, with a gain/bias model
/// and Huber weights, at the template pyramid level that matches the target's image size.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"
#include "edgepose/est/planar_target/lens_distortion.hpp"

namespace edgepose::est::planar_target {

struct DenseAlignConfig {
  bool enabled = true;
  int max_points = 3000;         ///< template pixels used per pyramid level (highest gradient, spread on a grid)
  int iterations = 15;           ///< Gauss-Newton steps at the matched level
  int coarse_iterations = 8;     ///< and at the next coarser level first (image pyramid level 1)
  double huber_k = 1.345;        ///< Huber threshold in robust sigmas (MAD of the residuals)
  double max_corner_shift_px = 4.0;  ///< accepted only if no template corner moves further (image px) ...
  double max_corner_shift_rel = 0.03;  ///< ... or than this share of the quad's diagonal, whichever is larger
  /// A refined alignment this well correlated (ZNCC) may move the corners up to wide_shift_rel of
  /// the diagonal: a steep far view's feature homography extrapolates its corners from a patch
  /// of inliers (a 4 m, 60 deg view of the bench: 26 px off on a ~90 px quad, refined to < 1 deg).
  double wide_min_zncc = 0.9;
  double wide_shift_rel = 0.3;
  double min_valid_share = 0.5;  ///< of the selected pixels that must land inside the image
};

/// Fixed memory after configure(): the template pyramid, the selected pixels and the scratch
/// vectors are sized there; refine() allocates nothing (the coarse image level is written into
/// a buffer sized for the capacity at construction).
class DenseHomography {
 public:
  DenseHomography(const DenseAlignConfig& config, int max_width, int max_height);

  /// Learns the template (8-bit, one channel). Configure time: allocates.
  /// Errors: invalid_argument (empty, not 8-bit single channel).
  core::Status configure(const cv::Mat& template_grey);

  struct Outcome {
    bool accepted = false;       ///< lowered the photometric error and stayed near the input
    cv::Matx33d H_image_template = cv::Matx33d::eye();  ///< refined (the input when not accepted)
    double error_before = 0.0;   ///< robust mean |residual| (grey levels) at the input homography
    double error_after = 0.0;    ///< the same at the refined one (same sigma)
    double corner_shift_px = 0.0;  ///< largest template-corner displacement, input -> refined
    double zncc = 0.0;           ///< normalised cross-correlation template / image at the refined one
    int level = 0;               ///< template pyramid level used (0: full size)
    int points = 0;              ///< selected pixels that landed in the image at the end
    int iterations = 0;
  };

  /// Refines `H` (template px -> image px; undistorted image px when `lens` is not identity, and
  /// then the image is sampled at lens.distort(H x)). `image`: 8-bit one channel.
  Outcome refine(const cv::Mat& image, const cv::Matx33d& H, const LensDistortion& lens) noexcept;

  bool configured() const noexcept { return !levels_.empty(); }

 private:
  struct Pixel {
    float u, v;               ///< normalised template coordinates (centre 0, half the long side 1)
    float t;                  ///< template grey level
    std::array<float, 8> sd;  ///< steepest-descent row: grad T . dW/dp at p = 0
  };
  struct Level {
    double scale = 1.0;       ///< level px per template px
    std::vector<Pixel> pixels;
  };
  /// Gauss-Newton on one level; `G` maps normalised template coordinates to image px.
  int iterate(const Level& level, const cv::Mat& image, double image_scale, const LensDistortion& lens, int iterations,
              cv::Matx33d& G) noexcept;
  /// Robust mean |residual| at G with the sigma given (<= 0: measured and returned in sigma).
  double cost(const Level& level, const cv::Mat& image, double image_scale, const LensDistortion& lens,
              const cv::Matx33d& G, double& sigma, int& valid) noexcept;
  /// Samples the warped image at every selected pixel; residuals and validity in scratch.
  int sample(const Level& level, const cv::Mat& image, double image_scale, const LensDistortion& lens,
             const cv::Matx33d& G) noexcept;
  double robust_sigma(int n) noexcept;

  DenseAlignConfig config_;
  std::vector<Level> levels_;
  cv::Matx33d N_ = cv::Matx33d::eye();  ///< template px -> normalised coordinates
  cv::Size template_size_;
  cv::Mat half_;                        ///< the image at half size (capacity-sized buffer)
  std::vector<float> value_;            ///< sampled image values per pixel
  std::vector<unsigned char> valid_;
  std::vector<float> residual_;
  std::vector<float> weight_;           ///< Huber weights of the last step
  std::vector<float> abs_scratch_;      ///< for the median
  double zncc_ = 0.0;                   ///< of the last cost() call
};

}  // namespace edgepose::est::planar_target
