// SPDX-License-Identifier: Apache-2.0
/// PlanarTargetLocator: finds a known textured flat target (a charging station's marker) in an
/// image and returns its camera-from-target pose: keypoints -> rBRIEF -> Hamming matches ->
/// USAC homography + guided refinement -> IPPE + LM, with tracking between frames.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "edgepose/core/pose.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/core/views.hpp"
#include "edgepose/est/planar_target/binary_matcher.hpp"
#include "edgepose/est/planar_target/camera_intrinsics.hpp"
#include "edgepose/est/planar_target/deblur.hpp"
#include "edgepose/est/planar_target/dense_homography.hpp"
#include "edgepose/est/planar_target/fast_hessian.hpp"
#include "edgepose/est/planar_target/planar_pose.hpp"
#include "edgepose/est/planar_target/wiener_deblur.hpp"

namespace edgepose::est::planar_target {

enum class Detector : std::uint8_t {
  fast_hessian,  ///< FastHessian keypoints (written here), intensity-centroid angle, rBRIEF
  orb,           ///< OpenCV's ORB: FAST + Harris ranking on a pyramid, rBRIEF
};

/// Deblurring before detection: `richardson_lucy` estimates a Gaussian defocus blur on each
/// detection window and deconvolves when it exceeds DeblurConfig::min_sigma_px (GaussianDeblur);
/// `wiener` estimates a linear motion blur (cepstrum) or else a Gaussian defocus and applies a
/// Wiener filter (WienerDeblur). Both skip sharp windows.
enum class Deblur : std::uint8_t { off, wiener, richardson_lucy };
/// What the detector sees: `grey` (BT.601 luma, one channel) or `geusebroek_e`: the Gaussian
/// colour model's intensity E and the invariant C_lambda = E_lambda / E (two channels, each
/// detected and matched separately), so equal-grey regions of different colour stay distinct.
/// Grey input images always give one channel.
enum class ColourModel : std::uint8_t { grey, geusebroek_e };

struct PreprocessConfig {
  Deblur deblur = Deblur::off;
  DeblurConfig deblur_params;
  WienerConfig wiener_params;
  ColourModel colour = ColourModel::grey;
};

class PlanarTargetLocator {
 public:
  struct Config {
    Detector detector = Detector::orb;      ///< orb: 98 % precise on the rendered sharp set (fast-hessian 88 %)
    PreprocessConfig preprocess;
    FastHessianConfig fast_hessian;        ///< image side; the template uses the same settings
    int orb_features = 1000;               ///< Detector::orb: per image and per template
    MatchConfig match;
    double usac_threshold_px = 3.0;        ///< USAC_MAGSAC inlier threshold (its sigma bound)
    int usac_max_iterations = 2000;
    double usac_confidence = 0.999;
    int refine_iterations = 3;             ///< guided re-match + least-squares refit passes
    float refine_radius_px = 8.0f;         ///< first pass window; halves each pass, >= 3 px
    double refine_inlier_px = 2.0;         ///< residual kept for the least-squares refit
    int min_template_keypoints = 50;       ///< fewer: configure_template() fails
    int template_levels = 4;               ///< template pyramid: full, 1/2, 1/4, 1/8 size (>= 32 px)
    float template_scale_step = 0.5f;      ///< each template level is this times the previous
    /// Each template level is detected on a copy padded by this many reflected pixels, so that
    /// features near its edges survive rBRIEF's 31 px border cull (a 100 px level kept 6 of
    /// them without). Only keypoints inside the level are kept.
    int template_pad_px = 48;
    /// Affine-simulated template views (ASIFT, Morel & Yu, SIAM J. Imaging Sci. 2(2), 2009,
    /// sec. 4): the template compressed by `template_tilt` along `template_tilt_views` directions
    /// 180 / n deg apart, each with its own pyramid, so a target seen at ~60 deg still finds
    /// descriptors of its foreshortened look (rendered bench, sharp: 68 -> 80 % correct). 0: off.
    int template_tilt_views = 4;
    float template_tilt = 2.0f;
    int template_tilt_max_keypoints = 400;  ///< strongest kept per simulated view and level
    int min_inliers = 20;                  ///< fewer: no_target
    /// Coarse to fine: when the full search's homography (even one short of the evidence
    /// tests, with >= fine_min_inliers USAC inliers) puts a target of <= fine_max_px across in
    /// the image, its window (+ fine_margin_px) is upsampled 2x and searched again, guided.
    bool fine_upsample = true;
    int fine_max_px = 240;
    int fine_margin_px = 24;
    int fine_min_inliers = 6;
    double min_inlier_ratio = 0.2;         ///< inliers / initial matches below this: no_target
    double max_reproj_px = 3.0;            ///< pose RMS reprojection above this: no_target
    /// IPPE's two refined solutions explain the points within this error ratio: the tilt is
    /// ambiguous (a small or far target), status degenerate with rx, ry flagged. Measured on the
    /// rendered benchmark: every pose off by > 5 deg had a ratio < 1.22; 9 % of good ones too.
    double min_ambiguity_ratio = 1.25;
    /// The same test when the photometric refinement is enabled but does not accept (it did not
    /// confirm the keypoint homography): a stronger margin is needed. Measured (rendered bench,
    /// motion 9 px, orb): a 3 m, 60 deg view took the mirrored IPPE branch (129 deg off) at a
    /// ratio of 1.41 with the refinement refused; the correct unrefined poses had 1.33-1.44.
    double min_ambiguity_ratio_unrefined = 1.5;
    /// Rotation 1-sigma (largest axis of the covariance) above this: tilt not usable, status
    /// degenerate as above. A near-frontal target of ~150 px can converge to one wrong minimum
    /// (11 deg off, sigma 2 deg, measured) that the ambiguity test cannot see; with one match
    /// per image point (no duplicate template features) a 3 m frontal view was 5.5 deg off at a
    /// largest sigma between 1.2 and 1.5 deg (rendered bench), hence 1.2.
    double max_rotation_sigma_deg = 1.2;
    double min_area_px2 = 400.0;           ///< smaller projected quad: no_target
    bool tracking = true;                  ///< reuse the last homography to predict and search
    float track_margin_px = 40.0f;         ///< search window grows by this around the prediction
    float track_radius_px = 20.0f;         ///< guided matching radius around predicted points
    /// Photometric refinement of the feature homography (DenseHomography: inverse-compositional
    /// Lucas-Kanade on the template level matching the target's image size); when it lowers the
    /// photometric error and stays near the feature fit, the pose is solved from a
    /// dense_grid x dense_grid grid of template points mapped by the refined homography.
    DenseAlignConfig dense;
    int dense_grid = 8;
  };
  /// Fixed capacities; scratch is allocated for them at construction.
  struct Capacity {
    int max_width = 1920;
    int max_height = 1080;
    int max_keypoints = 2000;  ///< per channel, image and template
  };
  /// Template -> image homography and its evidence.
  struct HomographyEstimate {
    bool found = false;
    bool tracked = false;            ///< came from the tracking window, not a full search
    cv::Matx33d H_image_template = cv::Matx33d::eye();
    std::array<cv::Point2f, 4> corners_px{};  ///< template corners (tl, tr, br, bl) in the image
    int keypoints = 0;               ///< detected in the image (or window)
    int matches = 0;                 ///< after the ratio and cross checks
    int inliers = 0;                 ///< after guided refinement
    double inlier_ratio = 0.0;
    double homography_rms_px = 0.0;  ///< over the inliers
    float blur_sigma_px = 0.0f;      ///< estimated defocus (Deblur::richardson_lucy, or wiener's gaussian)
    float motion_blur_px = 0.0f;     ///< Deblur::wiener: estimated motion length (0: none found)
    float motion_angle_deg = 0.0f;   ///< and its direction
    bool deblurred = false;          ///< the detector saw the deconvolved image
    bool fine = false;               ///< came from the 2x upsampled coarse-to-fine pass
  };
  struct Result {
    bool found = false;              ///< false: no pose (status no_target), fields below unset
    core::PoseStatus status = core::PoseStatus::no_target;
    HomographyEstimate homography;
    /// Camera from target: origin at the template centre, x right, y down, z into the target (m).
    Eigen::Matrix4d T_cam_target = Eigen::Matrix4d::Identity();
    /// [tx ty tz rx ry rz] (m, rad; right perturbation), as PoseMsg carries it.
    Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
    double reproj_px = 0.0;          ///< RMS over the inliers after LM
    double ambiguity_ratio = 0.0;    ///< other IPPE solution's error / chosen one's (inf: one pose)
    std::uint8_t degenerate_axes = 0;  ///< PoseMsg's bits: 3 (rx) and 4 (ry) when ambiguous
    /// The photometric refinement: accepted (T_cam_target from the refined homography's grid),
    /// its robust mean residual before / after (grey levels) and the template level it used.
    /// Covariance, reproj_px and ambiguity_ratio stay the keypoints' (a conservative bound).
    bool dense_refined = false;
    double dense_zncc = 0.0;         ///< template / image correlation at the refined homography
    double dense_error_before = 0.0;
    double dense_error_after = 0.0;
    int dense_level = -1;
  };

  PlanarTargetLocator(const Config& config, const Capacity& capacity);

  /// Learns the template (8-bit grey or BGR). Errors: invalid_argument (empty, larger than the
  /// capacity, fewer than min_template_keypoints features).
  core::Status configure_template(const cv::Mat& template_image) noexcept;
  /// The target's metric size (the template's full width and height) and the camera.
  /// Errors: invalid_argument (non-positive size, camera without a valid size).
  core::Status configure_target(double width_m, double height_m, const CameraIntrinsics& camera) noexcept;

  /// Template -> image homography only (no camera needed). Image: 8-bit grey or BGR.
  /// Errors: invalid_state (no template), invalid_argument (type, larger than the capacity).
  core::Result<HomographyEstimate> locate_homography(const cv::Mat& image) noexcept;
  /// Pose of the target. Errors: invalid_state (not configured), invalid_argument (image type,
  /// or size other than the camera's). A missing target is found = false, not an error.
  core::Result<Result> locate(const cv::Mat& image) noexcept;
  /// Same, on a HAL frame (mono8, bgr8 or rgb8). Errors also: unsupported (other formats).
  core::Result<Result> locate(const core::ImageView& image) noexcept;

  /// The result as a PoseMsg of "target" in "cam" (T_cam_target, covariance); quality is
  /// min(1, inliers / 100) x min(1, 1 px / reproj_px); status no_target carries no pose.
  static core::PoseMsg to_pose(const Result& result, const core::FrameMeta& meta, std::uint64_t sequence) noexcept;

  /// Forget the last pose: the next frame is searched from scratch.
  void reset_tracking() noexcept { have_track_ = false; }
  const Config& config() const noexcept { return config_; }
  int template_keypoints() const noexcept { return static_cast<int>(template_points_.size()); }
  /// The template's features (template pixels; class_id = channel) and their rBRIEF rows.
  const std::vector<cv::KeyPoint>& template_points() const noexcept { return template_points_; }
  const cv::Mat& template_descriptors() const noexcept { return template_descriptors_; }

 private:
  static constexpr int kMaxChannels = 2;
  static constexpr int kMinTemplateLevelPx = 32;  ///< smaller template levels are not used
  static constexpr float kChromaGain = 60.0f;   ///< C_lambda -> 8 bit: 128 + gain x C_lambda
  static constexpr float kChromaFloor = 8.0f;   ///< added to E so dark pixels do not blow up C_lambda
  core::Status prepare(const cv::Mat& image, bool rgb) noexcept;
  core::Status detect_describe(const cv::Rect& window, std::vector<cv::KeyPoint>& points, cv::Mat& storage,
                               cv::Mat& descriptors, std::array<cv::Range, kMaxChannels>& ranges) noexcept;
  void match_channels(bool guided, float radius_px) noexcept;
  core::Result<HomographyEstimate> homography_impl(const cv::Mat& image, bool rgb) noexcept;
  core::Result<Result> locate_impl(const cv::Mat& image, bool rgb) noexcept;
  core::Result<PlanarPoseResult> grid_pose(const cv::Matx33d& H) noexcept;
  core::Status add_template_view(const cv::Mat& view, const cv::Matx23d& view_to_template, int max_keypoints,
                                 std::vector<cv::KeyPoint>& points, cv::Mat& descriptors);
  int template_rows() const noexcept;
  bool fit_and_refine(HomographyEstimate& est) noexcept;
  bool plausible(const HomographyEstimate& est) const noexcept;
  void quad_of(HomographyEstimate& est) const noexcept;
  bool small_quad(const HomographyEstimate& est, cv::Size image) const noexcept;
  bool fine_pass(const cv::Matx33d& H, cv::Size image, HomographyEstimate& est) noexcept;
  void predict(const cv::Matx33d& H) noexcept;
  void collect(const std::vector<Match>& matches) noexcept;
  void undistort_keypoints() noexcept;
  cv::Rect window_of(const cv::Matx33d& H, float margin, cv::Size image) const noexcept;

  Config config_;
  Capacity capacity_;
  FastHessian fast_hessian_;
  cv::Ptr<cv::ORB> orb_;
  BinaryMatcher matcher_;
  // Template
  cv::Size template_size_;
  cv::Size template_limit_;  ///< the template being configured (its features must fall inside)
  std::vector<cv::KeyPoint> template_points_;
  std::vector<std::uint8_t> template_tilted_;  ///< 1: from an affine-simulated view
  static constexpr double kTiltedFrom = 1.25;   ///< foreshortening ratio that brings tilted views in
  cv::Mat template_storage_;      ///< rows: descriptors of every channel
  cv::Mat template_descriptors_;  ///< view of the rows in use
  std::array<cv::Range, kMaxChannels> template_ranges_{};
  float metres_per_px_x_ = 0.0f;  ///< template pixel -> target metres
  float metres_per_px_y_ = 0.0f;
  bool have_template_ = false;
  bool have_target_ = false;
  CameraIntrinsics camera_;
  CameraIntrinsics pinhole_;   ///< camera_ without distortion: PnP on undistorted points
  LensDistortion lens_;        ///< keypoints are undistorted before the homography
  DenseHomography dense_;
  // Tracking
  bool have_track_ = false;
  cv::Matx33d last_H_ = cv::Matx33d::eye();
  // Workspace: reserved at construction, cleared per frame.
  std::array<cv::Mat, kMaxChannels> channel_buf_;  ///< capacity-sized 8-bit planes
  std::array<cv::Mat, kMaxChannels> channels_;     ///< views of the current image's size
  std::unique_ptr<GaussianDeblur> deblur_;         ///< only with Deblur::richardson_lucy
  std::unique_ptr<WienerDeblur> wiener_;           ///< only with Deblur::wiener
  BlurKernel kernel_;                              ///< wiener's estimate for the current window
  std::array<cv::Mat, kMaxChannels> fine_buf_;     ///< the 2x upsampled window (coarse to fine)
  std::array<cv::Mat, kMaxChannels> deblur_buf_;   ///< the deblurred planes, capacity-sized
  float blur_sigma_px_ = 0.0f;
  bool deblurred_ = false;
  bool tracking_now_ = false;       ///< inside the tracking window search (predict() prunes)
  bool learning_template_ = false;  ///< configure_template() is running: no deblurring
  int n_channels_ = 1;
  std::vector<cv::KeyPoint> image_points_;
  std::vector<cv::KeyPoint> scratch_points_;
  cv::Mat scratch_descriptors_;
  cv::Mat image_storage_;
  cv::Mat image_descriptors_;
  std::array<cv::Range, kMaxChannels> image_ranges_{};
  std::vector<Match> matches_;
  std::vector<Match> scratch_matches_;
  std::vector<cv::Point2f> predicted_;
  std::vector<cv::Point2f> src_;
  std::vector<cv::Point2f> dst_;
  std::vector<int> match_of_src_;
  std::vector<unsigned char> mask_;
  std::vector<cv::Point3f> object_m_;
  std::vector<cv::Point2f> image_px_;
  std::vector<cv::Point3f> grid_m_;
  std::vector<cv::Point2f> grid_px_;
};

}  // namespace edgepose::est::planar_target
