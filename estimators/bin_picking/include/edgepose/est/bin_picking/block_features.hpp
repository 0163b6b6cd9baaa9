// SPDX-License-Identifier: Apache-2.0
/// BlockFeatureExtractor: segments the block in an image, fits its four sides and corners, and
/// computes the paper's twelve image variables (docs/bin-picking-regression.md, "Image variables").
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"
#include "edgepose/est/bin_picking/linear_pose_model.hpp"

namespace edgepose::est::binpick {

struct BlockFeatureConfig {
  int image_width = 0;          ///< px; every image must have this size
  int image_height = 0;         ///< px
  int threshold = -1;           ///< block vs floor grey level 0..255; -1: Otsu per image
  double min_contrast = 40.0;   ///< mean grey above minus below the threshold, else no block
  double min_area_px = 5000.0;  ///< a blob smaller than this is noise
  double max_area_fraction = 0.25;  ///< a blob larger than this part of the image is not the block
  double corner_exclusion = 0.25;   ///< contour points this close to a corner (x the rectangle's
                                    ///< short side) are left out of the side-line fits
};

/// Why a block was or was not found.
enum class BlockOutcome : std::uint8_t {
  found,
  no_block,       ///< no blob of block size and contrast
  several_blobs,  ///< more than one blob of block size: refuse rather than guess
  at_border,      ///< the blob touches the image border (cut off: its corners are not in view)
};
const char* to_string(BlockOutcome o) noexcept;

struct BlockFeatures {
  BlockOutcome outcome = BlockOutcome::no_block;
  bool found() const noexcept { return outcome == BlockOutcome::found; }
  /// The paper's variables in kFeatureNames order (valid when found).
  FeatureVector values{};
  /// P1..P4 (px, image u right, v down): P1, P2 at the end the long axis points to (angle mU),
  /// P1 and P4 on the long side to its left (counter-clockwise, in the image seen with v up).
  std::array<Eigen::Vector2d, 4> corners{};
  double blob_area_px = 0;   ///< pixels of the segmented blob
  int blobs = 0;             ///< blobs of block size seen
  int threshold = 0;         ///< grey level used
};

class BlockFeatureExtractor {
 public:
  struct Stats {
    std::uint64_t images = 0;           ///< extract() calls that ran
    std::uint64_t found = 0;
    std::uint64_t not_found = 0;        ///< no_block, several_blobs, at_border
    std::uint64_t rejected_inputs = 0;  ///< wrong size or type
  };

  /// Allocates the grey and mask images. Errors: invalid_config (size not positive, threshold
  /// outside -1..255, areas or exclusion out of range).
  core::Status configure(const BlockFeatureConfig& config);

  /// Features of one 8-bit image (CV_8UC3 BGR or CV_8UC1). No heap allocation of ours after
  /// configure; OpenCV's contour search allocates (marked at the call). Never throws.
  /// Errors: invalid_state (not configured), invalid_argument (size or type differs; counted).
  /// A missing block is not an error: outcome says why.
  core::Result<BlockFeatures> extract(const cv::Mat& image) noexcept;

  const Stats& stats() const noexcept { return stats_; }
  const BlockFeatureConfig& config() const noexcept { return config_; }

 private:
  BlockFeatureConfig config_;
  bool configured_ = false;
  cv::Mat grey_, mask_;
  std::vector<std::vector<cv::Point>> contours_;
  Stats stats_;
};

/// The twelve variables from four corners ordered as BlockFeatures::corners (the definitions
/// of docs/bin-picking-regression.md); exposed for tests.
FeatureVector features_from_corners(const std::array<Eigen::Vector2d, 4>& p) noexcept;

}  // namespace edgepose::est::binpick
