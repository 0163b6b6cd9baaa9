// SPDX-License-Identifier: Apache-2.0
#include "frame_estimator.hpp"

#include <algorithm>

#include "backend_registry.hpp"

#if EDGEPOSE_HAVE_PLANAR_TARGET
#include <opencv2/imgcodecs.hpp>

#include "edgepose/est/planar_target/camera_intrinsics.hpp"
#include "edgepose/est/planar_target/planar_target.hpp"
#endif

#if EDGEPOSE_RUNNER_BINPICK_PNP
#include <opencv2/imgproc.hpp>

#include "edgepose/est/bin_picking/block_pose.hpp"
#include "edgepose/est/bin_picking/block_pose_frames.hpp"
#include "edgepose/est/planar_target/camera_intrinsics.hpp"
#endif

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

#if EDGEPOSE_HAVE_PLANAR_TARGET || EDGEPOSE_RUNNER_BINPICK_PNP
namespace {
// K.yaml of an image estimator, refused when its images would not fit the board's capacities.
core::Result<est::planar_target::CameraIntrinsics> read_intrinsics_within_capacity(const Board& board,
                                                                                   const std::string& path) {
  auto camera = est::planar_target::read_camera_intrinsics(path.c_str());
  if (!camera) return fail(camera.error());
  const Capacities& caps = board.capacities;
  if (static_cast<std::size_t>(camera->width) > caps.max_image_width ||
      static_cast<std::size_t>(camera->height) > caps.max_image_height) {
    return fail(make_error(Errc::invalid_argument, "runner", "%s: a %dx%d camera exceeds capacities.max_image_width/height (%zux%zu)",
                           path.c_str(), camera->width, camera->height, caps.max_image_width, caps.max_image_height));
  }
  return camera;
}
}  // namespace
#endif

#if EDGEPOSE_HAVE_PLANAR_TARGET
namespace {
namespace pt = est::planar_target;

class PlanarTargetEstimator final : public FrameEstimator {
 public:
  PlanarTargetEstimator(const pt::PlanarTargetLocator::Config& config, const pt::PlanarTargetLocator::Capacity& capacity,
                        const pt::CameraIntrinsics& camera)
      : locator_(config, capacity), width_(static_cast<std::uint32_t>(camera.width)),
        height_(static_cast<std::uint32_t>(camera.height)) {}

  pt::PlanarTargetLocator& locator() noexcept { return locator_; }

  core::PoseMsg update(const core::ImageView& image, std::uint64_t sequence) noexcept override {
    auto result = locator_.locate(image);
    if (result) return pt::PlanarTargetLocator::to_pose(*result, image.meta, sequence);
    ++errors_;
    last_error_ = result.error();
    locator_.reset_tracking();  // the next good frame is searched from scratch
    pt::PlanarTargetLocator::Result none;
    none.status = core::PoseStatus::fault;
    return pt::PlanarTargetLocator::to_pose(none, image.meta, sequence);  // frames and time, no pose
  }
  std::uint64_t errors() const noexcept override { return errors_; }
  const core::Error& last_error() const noexcept override { return last_error_; }
  std::uint32_t width() const noexcept override { return width_; }
  std::uint32_t height() const noexcept override { return height_; }

 private:
  pt::PlanarTargetLocator locator_;
  std::uint32_t width_, height_;
  std::uint64_t errors_ = 0;
  core::Error last_error_;
};

core::Result<std::unique_ptr<FrameEstimator>> make_planar_target(const Board& board) {
  const PlanarTargetSpec& spec = board.estimator.planar_target;
  auto camera = read_intrinsics_within_capacity(board, spec.intrinsics);
  if (!camera) return fail(camera.error());
  cv::Mat tmpl;
  try {
    tmpl = cv::imread(spec.template_path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return fail(make_error(Errc::corrupt_data, "runner", "%s: %s", spec.template_path.c_str(), e.msg.c_str()));
  }
  if (tmpl.empty()) {
    return fail(make_error(Errc::not_found, "runner", "%s: cannot read the template (missing, or not PNG/JPEG/PNM)",
                           spec.template_path.c_str()));
  }
  pt::PlanarTargetLocator::Config config;
  config.detector = spec.detector == "orb" ? pt::Detector::orb : pt::Detector::fast_hessian;
  config.tracking = spec.tracking;
  config.min_inliers = spec.min_inliers;
  if (spec.colour == "invariant") config.preprocess.colour = pt::ColourModel::geusebroek_e;
  if (spec.deblur == "rl") config.preprocess.deblur = pt::Deblur::richardson_lucy;
  pt::PlanarTargetLocator::Capacity capacity;
  capacity.max_width = std::max({camera->width, tmpl.cols, 64});
  capacity.max_height = std::max({camera->height, tmpl.rows, 64});
  auto estimator = std::make_unique<PlanarTargetEstimator>(config, capacity, *camera);
  if (auto ok = estimator->locator().configure_template(tmpl); !ok) {
    return fail(make_error(ok.error().code, "runner", "%s: %s", spec.template_path.c_str(), ok.error().message().data()));
  }
  EDGEPOSE_TRY(estimator->locator().configure_target(spec.width_m, spec.height_m, *camera));
  return estimator;
}
}  // namespace
#endif

#if EDGEPOSE_RUNNER_BINPICK_PNP
namespace {
namespace bp = est::binpick;

// binpick-pnp (docs/bin-picking-pnp.md): the block's pose in the camera frame ("cam"), or in
// the robot's base frame ("base") with a hand-eye; the estimator's own PoseMsg (no_target,
// identity, when no block is seen).
class BinpickPnpEstimator final : public FrameEstimator {
 public:
  BinpickPnpEstimator(const bp::BlockPoseConfig& config, const est::planar_target::CameraIntrinsics& camera,
                      const Eigen::Matrix4d* T_base_cam)
      : estimator_(config, camera), in_base_(T_base_cam != nullptr),
        T_base_cam_(T_base_cam ? *T_base_cam : Eigen::Matrix4d::Identity()),
        bgr_(camera.height, camera.width, CV_8UC3),  // rgb8 is swapped into this, allocated once
        width_(static_cast<std::uint32_t>(camera.width)), height_(static_cast<std::uint32_t>(camera.height)) {}

  core::PoseMsg update(const core::ImageView& image, std::uint64_t sequence) noexcept override {
    auto result = locate(image);
    if (result) {
      const bp::BlockPose pose = in_base_ && result->found ? bp::to_base_frame(*result, T_base_cam_) : *result;
      return bp::to_pose_msg(pose, in_base_ ? "base" : "cam", sequence, image.meta.stamp.t_sample_ns);
    }
    ++errors_;
    last_error_ = result.error();
    core::PoseMsg none = bp::to_pose_msg(bp::BlockPose{}, in_base_ ? "base" : "cam", sequence, image.meta.stamp.t_sample_ns);
    none.status = core::PoseStatus::fault;  // frames and time, no pose
    return none;
  }
  std::uint64_t errors() const noexcept override { return errors_; }
  const core::Error& last_error() const noexcept override { return last_error_; }
  std::uint32_t width() const noexcept override { return width_; }
  std::uint32_t height() const noexcept override { return height_; }

 private:
  // The view as a cv::Mat header over the borrowed bytes (no copy); rgb8 swapped to BGR.
  // Errors: invalid_argument (a pixel format other than mono8/rgb8/bgr8; the estimator's own
  // for a size other than the intrinsics').
  core::Result<bp::BlockPose> locate(const core::ImageView& image) noexcept {
    void* data = const_cast<std::byte*>(image.data);  // read only: cv::Mat has no const header
    const int rows = static_cast<int>(image.height), cols = static_cast<int>(image.width);
    switch (image.format) {
      case core::PixelFormat::mono8: return estimator_.locate(cv::Mat(rows, cols, CV_8UC1, data, image.stride_bytes));
      case core::PixelFormat::bgr8: return estimator_.locate(cv::Mat(rows, cols, CV_8UC3, data, image.stride_bytes));
      case core::PixelFormat::rgb8:
        if (image.width != width_ || image.height != height_) break;  // the estimator says why
        try {
          cv::cvtColor(cv::Mat(rows, cols, CV_8UC3, data, image.stride_bytes), bgr_, cv::COLOR_RGB2BGR);
        } catch (const cv::Exception& e) {
          return fail(make_error(Errc::corrupt_data, "runner", "binpick-pnp: %s", e.msg.c_str()));
        }
        return estimator_.locate(bgr_);
      default:
        return fail(make_error(Errc::invalid_argument, "runner", "binpick-pnp reads mono8, rgb8 or bgr8 images"));
    }
    return estimator_.locate(cv::Mat(rows, cols, CV_8UC3, data, image.stride_bytes));
  }

  bp::BlockPoseEstimator estimator_;
  bool in_base_;
  Eigen::Matrix4d T_base_cam_;
  cv::Mat bgr_;
  std::uint32_t width_, height_;
  std::uint64_t errors_ = 0;
  core::Error last_error_;
};

core::Result<std::unique_ptr<FrameEstimator>> make_binpick_pnp(const Board& board) {
  const BinpickPnpSpec& spec = board.estimator.binpick_pnp;
  auto camera = read_intrinsics_within_capacity(board, spec.intrinsics);
  if (!camera) return fail(camera.error());
  bp::BlockPoseConfig config;
  config.block.length_m = spec.block_mm[0] / 1000.0;
  config.block.width_m = spec.block_mm[1] / 1000.0;
  config.block.height_m = spec.block_mm[2] / 1000.0;
  if (spec.tilt_prior_deg >= 0.0) config.tilt_prior_sigma_deg = spec.tilt_prior_deg;
  Eigen::Matrix4d T_base_cam = Eigen::Matrix4d::Identity();
  if (!spec.hand_eye.empty()) {
    auto he = bp::read_hand_eye(spec.hand_eye.c_str());
    if (!he) return fail(he.error());
    T_base_cam = *he;
    config.floor_up_cam = T_base_cam.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d::UnitZ();  // base z, camera frame
  }
  return std::unique_ptr<FrameEstimator>(
      std::make_unique<BinpickPnpEstimator>(config, *camera, spec.hand_eye.empty() ? nullptr : &T_base_cam));
}
}  // namespace
#endif

core::Result<std::unique_ptr<FrameEstimator>> make_frame_estimator(const Board& board) {
  const EstimatorInfo* info = find_estimator(board.estimator.kind);
  if (info == nullptr || info->input != BackendRole::frame) {
    return fail(make_error(Errc::invalid_config, "runner", "estimator '%s' does not read images", board.estimator.kind.c_str()));
  }
  if (!info->built) return fail(not_built_error("estimator", info->name, info->provider));
#if EDGEPOSE_HAVE_PLANAR_TARGET
  if (board.estimator.kind == "planar-target") return make_planar_target(board);
#endif
#if EDGEPOSE_RUNNER_BINPICK_PNP
  if (board.estimator.kind == "binpick-pnp") return make_binpick_pnp(board);
#endif
  return fail(not_built_error("estimator", info->name, info->provider));
}

}  // namespace edgepose::tools
