// SPDX-License-Identifier: Apache-2.0
#include "frame_estimator.hpp"

#include <algorithm>

#include "backend_registry.hpp"

#if EDGEPOSE_HAVE_PLANAR_TARGET
#include <opencv2/imgcodecs.hpp>

#include "edgepose/est/planar_target/camera_intrinsics.hpp"
#include "edgepose/est/planar_target/planar_target.hpp"
#endif

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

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
  auto camera = pt::read_camera_intrinsics(spec.intrinsics.c_str());
  if (!camera) return fail(camera.error());
  const Capacities& caps = board.capacities;
  if (static_cast<std::size_t>(camera->width) > caps.max_image_width ||
      static_cast<std::size_t>(camera->height) > caps.max_image_height) {
    return fail(make_error(Errc::invalid_argument, "runner", "%s: a %dx%d camera exceeds capacities.max_image_width/height (%zux%zu)",
                           spec.intrinsics.c_str(), camera->width, camera->height, caps.max_image_width, caps.max_image_height));
  }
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

core::Result<std::unique_ptr<FrameEstimator>> make_frame_estimator(const Board& board) {
  const EstimatorInfo* info = find_estimator(board.estimator.kind);
  if (info == nullptr || info->input != BackendRole::frame) {
    return fail(make_error(Errc::invalid_config, "runner", "estimator '%s' does not read images", board.estimator.kind.c_str()));
  }
  if (!info->built) return fail(not_built_error("estimator", info->name, info->provider));
#if EDGEPOSE_HAVE_PLANAR_TARGET
  if (board.estimator.kind == "planar-target") return make_planar_target(board);
#endif
  return fail(not_built_error("estimator", info->name, info->provider));
}

}  // namespace edgepose::tools
