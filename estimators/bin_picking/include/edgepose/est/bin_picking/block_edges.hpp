// SPDX-License-Identifier: Apache-2.0
/// BlockEdges: finds the block's top face in a grey image and its four corners to sub-pixel
/// accuracy: coarse segmentation (Otsu on a reduced image, the most block-like contour), then
/// per side a 1D gradient search along the normal, a total-least-squares line, and the corners
/// as intersections of adjacent lines.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"

namespace edgepose::est::binpick {

/// Which way the block differs from the floor around it.
enum class BlockPolarity : std::uint8_t { bright, dark };

struct BlockEdgesConfig {
  BlockPolarity polarity = BlockPolarity::bright;
  int coarse_shrink = 4;            ///< segmentation on the image reduced by this factor (1, 2, 4, 8)
  double min_area_px2 = 2000.0;     ///< smallest silhouette, full-resolution px^2
  double min_rectangularity = 0.8;  ///< contour area / its minimum-area rectangle's area
  double min_aspect = 3.0;          ///< long / short side of that rectangle (block: 7.2 seen flat)
  double max_aspect = 15.0;
  double min_contrast = 12.0;       ///< grey levels between the block's inside and the floor around it
  double sample_spacing_px = 3.0;   ///< edge samples along each side
  double search_inside_px = 16.0;   ///< gradient search from this far inside the silhouette edge ...
  double search_outside_px = 6.0;   ///< ... to this far outside (side faces lie outside the top face)
  double refine_window_px = 3.0;    ///< second pass: search +-this around a predicted edge
  double min_gradient = 4.0;        ///< grey levels per px; weaker peaks are not edges
  double line_inlier_px = 1.0;      ///< line fit: points further than max(this, 3 sigma) are dropped
  double min_side_coverage = 0.5;   ///< fraction of a side's samples that must give an edge point
};

/// The four top-face corners in the image (px, after the coarse image is scaled back), ordered
/// with the long side first (0 -> 1) and a negative signed area in pixel coordinates (y down),
/// which is how a block whose top face faces the camera projects (see block_pose.hpp).
struct TopFace {
  std::array<Eigen::Vector2d, 4> corners_px{};
  std::array<double, 4> line_sigma_px{};   ///< RMS distance of each side's points to its line
  std::array<int, 4> line_points{};        ///< points kept per side
  std::array<double, 4> side_bias_px{};    ///< two-edge correction applied per side (px, outward +)
  int candidates = 0;                      ///< block-like silhouettes seen in the image
};

class BlockEdges {
 public:
  /// Scratch for images up to width x height (px) is allocated here.
  BlockEdges(const BlockEdgesConfig& config, int width, int height);

  /// Coarse step: the silhouette of the most block-like blob as a rectangle (corners ordered as
  /// TopFace). found is false when no blob passes the area, rectangularity, aspect and contrast
  /// tests, or the best one touches the image border. `grey` is CV_8UC1 of the configured size.
  /// Errors: invalid_argument (wrong size or type).
  /// allocation boundary: cv::resize, cv::threshold and cv::findContours allocate inside OpenCV.
  core::Result<bool> segment(const cv::Mat& grey, TopFace& face) noexcept;

  /// Fine step: from approximate corners (the silhouette, or a projected pose), the sub-pixel top
  /// face. `window_px` <= 0 uses the wide first-pass search (inside_px .. outside_px of the
  /// given side, first edge met from the inside), > 0 searches +- window_px around it (nearest
  /// peak). Returns false when a side has too few edge points (a side hidden or off the image).
  ///
  /// `side_face_px` (narrow pass only): per side, the predicted width (px, along the outward
  /// normal) of the visible side face beyond it, 0 when hidden. Beyond a visible face's top
  /// edge lies its far edge; blur merges the two when the face is a few px wide and the
  /// gradient peak moves outward. The sides with hidden faces give the blur width (the second
  /// moment of their mean gradient profile); each visible side's mean profile is fitted with
  /// two Gaussians of that width at s0 and s0 + w (s0, w by grid search, amplitudes by linear
  /// least squares), its points are moved by the peak's offset from s0 and those whose peak is
  /// more than 1 px from the mean peak are dropped (TopFace::side_bias_px).
  /// No allocation, no throw.
  bool refine(const cv::Mat& grey, const std::array<Eigen::Vector2d, 4>& approx, double window_px,
              TopFace& face, const std::array<double, 4>* side_face_px = nullptr) noexcept;

  /// Edge points of the last refine(), per side (for tests and drawing).
  const std::vector<Eigen::Vector2d>& side_points(int side) const noexcept { return points_[static_cast<std::size_t>(side)]; }

 private:
  bool fit_line(std::vector<Eigen::Vector2d>& pts, Eigen::Vector3d& line, double& sigma) noexcept;

  BlockEdgesConfig config_;
  int width_;
  int height_;
  cv::Mat small_;  ///< reduced grey image
  cv::Mat mask_;   ///< its thresholded copy (findContours works on it in place)
  std::vector<std::vector<cv::Point>> contours_;
  std::array<std::vector<Eigen::Vector2d>, 4> points_;
  bool mean_peak(double s_from, std::size_t n_prof, double& s_peak) const noexcept;
  bool blur_width(double s_from, std::size_t n_prof, double s_peak, double& sigma) const noexcept;
  bool two_edge_bias(double s_from, std::size_t n_prof, double s_peak, double sigma, double& bias) noexcept;

  std::vector<float> profile_;
  std::vector<float> gradient_;
  std::vector<float> mean_gradient_;  ///< a side's gradient profiles summed (two-edge model)
  std::vector<double> offsets_;       ///< per point of a side: its peak's offset along the normal
  std::vector<float> gauss_table_;    ///< G on a 0.05 px grid for the current blur width
};

/// Orders four corners as TopFace documents (long side first, negative signed area). Of the two
/// long sides, the first is the one that runs towards +x in the image (+y when vertical): a
/// deterministic choice, either is right under the block's 180-degree symmetry.
void order_corners(std::array<Eigen::Vector2d, 4>& corners) noexcept;

}  // namespace edgepose::est::binpick
