// SPDX-License-Identifier: Apache-2.0
/// FastHessian: SURF's scale-space keypoint detector (box-filter determinant of Hessian on an
/// integral image), after Bay, Ess, Tuytelaars, Van Gool, "SURF", CVIU 110(3), 2008, sec. 3.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"

namespace edgepose::est::planar_target {

/// Detector settings; the defaults are the paper's (sec. 3.3: 4 intervals per octave, first
/// octave filters 9, 15, 21, 27 px) with a first-octave sampling step of 2 px.
struct FastHessianConfig {
  int octaves = 4;            ///< octave o uses lobes l = 2^(o+1) (i+1) + 1, filter size 3 l
  int intervals = 4;          ///< filter sizes per octave (>= 3; the outer two only bound NMS)
  int init_sample_px = 2;     ///< grid step of octave 0; doubles each octave
  float threshold = 40.0f;    ///< minimum det(H_approx) of the area-normalised filters, 8-bit grey
  int max_keypoints = 1500;   ///< the strongest are kept
  float orb_scale_factor = 1.2f;  ///< pyramid step of the rBRIEF stage that describes these
  int orb_levels = 12;            ///< levels of that pyramid: keypoint.octave lies in [0, levels)
};

/// Fixed-memory detector: the integral image and response layers are sized for the largest
/// image at construction; detect() only clear()s them.
class FastHessian {
 public:
  FastHessian(const FastHessianConfig& config, int max_width, int max_height);

  /// Detects keypoints in an 8-bit single-channel image (at most the construction size).
  /// Each keypoint has pt (px, sub-pixel: a 3D quadratic fit in x, y, scale, Brown & Lowe 2002, as Bay et al. sec. 3.3 do), size
  /// (20 sigma, the SURF descriptor window, sigma = 1.2 filter / 9), response, angle (intensity
  /// centroid, Rublee et al. ICCV 2011 sec. 3.2, degrees) and octave (the rBRIEF pyramid level
  /// whose 31 px patch best matches the scale). `out` is cleared; it keeps its capacity.
  /// Errors: invalid_argument (wrong type, larger than the construction size).
  core::Status detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out) noexcept;

  const FastHessianConfig& config() const noexcept { return config_; }

 private:
  struct Layer {
    int lobe = 0;   ///< l (px); filter size 3 l
    int step = 1;   ///< grid step (px)
    int cols = 0;   ///< grid size for the current image
    int rows = 0;
    std::vector<float> response;  ///< det(H) per grid cell, 0 near borders
  };
  void build_integral(const cv::Mat& gray) noexcept;
  void fill_layer(Layer& layer) noexcept;
  float orientation_deg(const cv::Mat& gray, float x, float y, float radius) const noexcept;

  FastHessianConfig config_;
  int max_width_;
  int max_height_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::int32_t> integral_;  ///< (w+1) x (h+1), row-major
  std::vector<Layer> layers_;           ///< octave-major
  std::vector<cv::KeyPoint> candidates_;
};

}  // namespace edgepose::est::planar_target
