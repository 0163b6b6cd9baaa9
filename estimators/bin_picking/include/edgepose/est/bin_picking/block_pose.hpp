// SPDX-License-Identifier: Apache-2.0
/// BlockPoseEstimator: the model-based bin-picking pose: the block's top face (BlockEdges),
/// IPPE's two solutions for the known top-face rectangle (planar_target's PlanarPose), each
/// refined by Gauss-Newton with a floor prior (MAP) and the better plausible one kept, a narrow
/// re-search of the edges around the projected pose, a covariance, and the reported pose made
/// canonical under the block's symmetries (block_pose_frames.hpp).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "edgepose/core/pose.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/est/bin_picking/block_edges.hpp"
#include "edgepose/est/planar_target/camera_intrinsics.hpp"

namespace edgepose::est::binpick {

/// The block (issue 5: 144 x 20 x 6.5 mm). Block frame: origin at the block's centre, x along
/// the length, y along the width, z out through the visible top face (z = height_m / 2), as the
/// simulated cell's labels (tools/binpick_sim) and the regression method use it.
struct BlockGeometry {
  double length_m = 0.144;
  double width_m = 0.020;
  double height_m = 0.0065;
};

struct BlockPoseConfig {
  BlockGeometry block;
  BlockEdgesConfig edges;
  int refine_passes = 2;           ///< narrow edge re-searches around the projected pose
  double max_reproj_px = 1.0;      ///< corners' RMS error after LM above this: not this block
  /// IPPE's other solution within this error ratio of the chosen one: chosen_by_prior is set
  /// (and, with tilt_prior_sigma_deg = 0, the smaller tilt wins).
  double ambiguity_ratio = 2.0;
  /// The floor's up direction in the camera frame (unit). Default: a camera looking straight
  /// down (its z axis into the floor). With a hand-eye, base z in the camera frame.
  Eigen::Vector3d floor_up_cam = Eigen::Vector3d(0.0, 0.0, -1.0);
  double max_tilt_deg = 30.0;      ///< top-face normal further from floor_up_cam: implausible
  /// The floor prior in the refinement: the top face's normal is floor_up_cam with this 1-sigma
  /// (deg); 0 (default): corners only, and when IPPE's two solutions fit within
  /// ambiguity_ratio the one nearer the floor wins. Measured on the rendered cell (blocks tilted
  /// up to 4 deg on stacks, 40 images each at 500 and 800 mm): corners only gave the best Z
  /// (0.17 / 0.20 mm RMSE) and tilt; a 1 deg prior there doubled Z (0.35 / 0.94 mm). For blocks
  /// lying flat on one floor a 1 deg prior helps (analytic scenes: Z 0.30 -> 0.12 mm).
  double tilt_prior_sigma_deg = 0.0;
  /// Floor on the corner noise (px) in the refinement and covariance: the line fits' own
  /// residuals say ~0.02 px, below what unmodelled effects (texture, the two-edge model's fit)
  /// leave; with this floor the true error stayed within 5 sigma in 40 of 40 analytic scenes.
  double min_corner_sigma_px = 0.25;
};

/// Why a locate() found no block (found false), or `none`.
enum class BlockMiss : std::uint8_t {
  none,
  no_blob,         ///< no block-like silhouette (area, rectangularity, aspect, contrast) inside the image
  no_edges,        ///< a side of the top face gave too few edge points
  implausible,     ///< neither IPPE solution faces the camera within max_tilt_deg of the floor
  reprojection,    ///< the corners do not fit the block's rectangle (max_reproj_px)
};
const char* to_string(BlockMiss miss) noexcept;

struct BlockPose {
  bool found = false;
  BlockMiss miss = BlockMiss::no_blob;
  core::PoseStatus status = core::PoseStatus::no_target;
  /// Parent-from-block (m): camera-from-block from locate(), base-from-block after
  /// to_base_frame(); canonical in that parent: U in (-90, 90] deg (block_pose_frames.hpp).
  Eigen::Matrix4d T_parent_block = Eigen::Matrix4d::Identity();
  /// [tx ty tz rx ry rz] (m, rad, right perturbation: PoseMsg's convention): the inverse of the
  /// refinement's information (corner noise from the line fits' residuals, plus the floor
  /// prior); NaN when not found.
  Eigen::Matrix<double, 6, 6> covariance =
      Eigen::Matrix<double, 6, 6>::Constant(std::numeric_limits<double>::quiet_NaN());
  double reproj_px = 0.0;        ///< corners' RMS reprojection error after LM
  double other_reproj_px = 0.0;  ///< the other IPPE solution's (inf: none)
  bool chosen_by_prior = false;  ///< the two solutions were within ambiguity_ratio: the floor chose
  double tilt_deg = 0.0;         ///< angle between the top face's normal and floor_up_cam
  float quality = 0.0f;          ///< 1 - reproj_px / max_reproj_px, halved when chosen by the prior
  std::array<Eigen::Vector2d, 4> corners_px{};  ///< sub-pixel top-face corners (px)
  int candidates = 0;            ///< block-like silhouettes; the largest is located
};

class BlockPoseEstimator {
 public:
  struct Stats {
    std::uint64_t frames = 0;
    std::uint64_t found = 0;
    std::uint64_t misses = 0;          ///< found false, any reason
    std::uint64_t chosen_by_prior = 0;
    std::uint64_t rejected_inputs = 0; ///< wrong size or pixel type
  };

  /// Allocates every buffer for camera.width x camera.height. The camera's distortion is used
  /// at the corners (PnP); the edges themselves are fitted as straight lines in the image.
  BlockPoseEstimator(const BlockPoseConfig& config, const planar_target::CameraIntrinsics& camera);

  /// Locates the largest block-like object. `image` is CV_8UC1 or CV_8UC3 (BGR) of the camera's
  /// size. Errors: invalid_argument (size or type differs: the detail says both sizes),
  /// corrupt_data (OpenCV failed). A missing block is found = false with `miss`, not an error.
  /// allocation boundary: segmentation (resize, threshold, findContours) and PnP
  /// (solvePnPGeneric, solvePnPRefineLM, projectPoints) allocate inside OpenCV; the edge search,
  /// line fits and everything else use buffers allocated at construction.
  core::Result<BlockPose> locate(const cv::Mat& image) noexcept;

  const Stats& stats() const noexcept { return stats_; }
  const BlockPoseConfig& config() const noexcept { return config_; }
  const planar_target::CameraIntrinsics& camera() const noexcept { return camera_; }

 private:
  /// IPPE + LM on the corners, the choice between the two solutions; false: implausible/reproj.
  core::Result<bool> solve(const TopFace& face, BlockPose& out) noexcept;
  double refine_pose(const std::array<Eigen::Vector2d, 4>& corners, double sigma_c, Eigen::Matrix4d& T,
                     Eigen::Matrix<double, 6, 6>& info, double& rms_px) const noexcept;
  /// The top face's corners projected from T_cam_top, and per side the width (px, outward) of
  /// the side face seen beyond it (0: hidden), for BlockEdges::refine's two-edge model.
  void project_top_face(const Eigen::Matrix4d& T_cam_top, std::array<Eigen::Vector2d, 4>& corners,
                        std::array<double, 4>& side_face_px) noexcept;

  BlockPoseConfig config_;
  planar_target::CameraIntrinsics camera_;
  BlockEdges edges_;
  cv::Mat grey_;
  std::vector<cv::Point3f> object_m_;  ///< top-face corners in the top-face frame (z = 0)
  std::vector<cv::Point2f> image_px_;
  std::vector<cv::Point2f> projected_px_;
  std::vector<cv::Point3f> box_m_;      ///< top (0..3) and bottom (4..7) corners, top-face frame
  std::vector<cv::Point2f> box_px_;
  Eigen::Matrix4d T_cam_top_ = Eigen::Matrix4d::Identity();
  Stats stats_;
};

}  // namespace edgepose::est::binpick
