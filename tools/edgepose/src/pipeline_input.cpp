// SPDX-License-Identifier: Apache-2.0
#include "pipeline_input.hpp"

#include "backend_registry.hpp"
#include "frame_estimator.hpp"
#include "scan_estimator.hpp"
#if EDGEPOSE_HAVE_ARAVIS
#include "edgepose/hal/aravis/aravis_frame_source.hpp"
#endif

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

const SourceSpec& input_of(const Board& board) {
  for (const SourceSpec& s : board.sources) {
    if (s.name == board.estimator.input) return s;
  }
  return board.sources.front();  // load_board guarantees the input exists
}

core::Error named(const char* what, const std::string& name, const core::Error& e) {
  return make_error(e.code, "runner", "%s '%s': %s", what, name.c_str(), e.message().data());
}

class ScanInput final : public PipelineInput {
 public:
  ScanInput(std::unique_ptr<hal::ScanSource> source, std::unique_ptr<ScanEstimator> estimator)
      : source_(std::move(source)), estimator_(std::move(estimator)) {}
  hal::Component& source() noexcept override { return *source_; }
  core::Status configure() override { return source_->configure(); }
  hal::SourceStats stats() const noexcept override { return source_->stats(); }
  core::Status acquire(std::int64_t timeout_ns) noexcept override {
    auto scan = source_->acquire(timeout_ns);
    if (!scan) return fail(scan.error());
    held_ = *scan;
    return {};
  }
  std::int64_t held_host_ns() const noexcept override { return held_.view.meta.stamp.t_host_ns; }
  core::PoseMsg estimate(std::uint64_t sequence) noexcept override { return estimator_->update(held_.view, sequence); }
  void release() noexcept override { (void)source_->release(held_); }

 private:
  std::unique_ptr<hal::ScanSource> source_;
  std::unique_ptr<ScanEstimator> estimator_;
  hal::Scan held_;
};

#if EDGEPOSE_HAVE_ARAVIS
using Camera = hal::aravis::AravisFrameSource;
#else
struct Camera {};  // no camera backend: nothing is ever software-triggered
#endif

class FrameInput final : public PipelineInput {
 public:
  /// `camera`: the source itself when it is an Aravis camera (size check, software trigger).
  FrameInput(std::unique_ptr<hal::FrameSource> source, std::unique_ptr<FrameEstimator> estimator, Camera* camera,
             bool software_trigger)
      : source_(std::move(source)), estimator_(std::move(estimator)), camera_(camera), software_trigger_(software_trigger) {}
  hal::Component& source() noexcept override { return *source_; }

  core::Status configure() override {
    EDGEPOSE_TRY(source_->configure());
#if EDGEPOSE_HAVE_ARAVIS
    // A camera's ROI fixes its image size: it must be the one the intrinsics describe.
    if (camera_ != nullptr && estimator_->width() != 0) {
      const hal::aravis::AravisSettings& s = camera_->settings();
      if (s.width != estimator_->width() || s.height != estimator_->height()) {
        return fail(make_error(Errc::invalid_config, "runner",
                               "the camera delivers %ux%u images (ROI at %u,%u), the estimator's intrinsics are for %ux%u",
                               s.width, s.height, s.x, s.y, estimator_->width(), estimator_->height()));
      }
    }
#endif
    return {};
  }
  hal::SourceStats stats() const noexcept override { return source_->stats(); }
  core::Status acquire(std::int64_t timeout_ns) noexcept override {
#if EDGEPOSE_HAVE_ARAVIS
    // One frame asked for per loop turn. A failed trigger needs no handling here: the acquire
    // below then times out or finds the camera gone, and the runner publishes `lost`.
    if (software_trigger_) (void)camera_->software_trigger();
#endif
    auto frame = source_->acquire(timeout_ns);
    if (!frame) return fail(frame.error());
    held_ = *frame;
    return {};
  }
  std::int64_t held_host_ns() const noexcept override { return held_.image.meta.stamp.t_host_ns; }
  core::PoseMsg estimate(std::uint64_t sequence) noexcept override { return estimator_->update(held_.image, sequence); }
  void release() noexcept override { (void)source_->release(held_); }
  std::uint64_t estimator_errors() const noexcept override { return estimator_->errors(); }
  const core::Error* last_estimator_error() const noexcept override {
    return estimator_->errors() != 0 ? &estimator_->last_error() : nullptr;
  }

 private:
  std::unique_ptr<hal::FrameSource> source_;
  std::unique_ptr<FrameEstimator> estimator_;
  [[maybe_unused]] Camera* camera_;
  [[maybe_unused]] bool software_trigger_;
  hal::Frame held_;
};

}  // namespace

core::Result<std::unique_ptr<PipelineInput>> make_pipeline_input(const Board& board) {
  const SourceSpec& input = input_of(board);
  const EstimatorInfo* kind = find_estimator(board.estimator.kind);
  if (kind != nullptr && kind->input == BackendRole::frame) {
    auto source = make_frame_source(input, board.capacities);
    if (!source) return fail(named("source", input.name, source.error()));
    auto estimator = make_frame_estimator(board);
    if (!estimator) return fail(named("estimator", board.estimator.kind, estimator.error()));
    Camera* camera = nullptr;
#if EDGEPOSE_HAVE_ARAVIS
    if (input.backend == "aravis") camera = static_cast<Camera*>(source->get());
#endif
    return std::make_unique<FrameInput>(std::move(*source), std::move(*estimator), camera,
                                        camera != nullptr && input.camera.trigger == "software");
  }
  auto source = make_scan_source(input, board.capacities);
  if (!source) return fail(named("source", input.name, source.error()));
  auto estimator = make_scan_estimator(board);
  if (!estimator) return fail(named("estimator", board.estimator.kind, estimator.error()));
  return std::make_unique<ScanInput>(std::move(*source), std::move(*estimator));
}

}  // namespace edgepose::tools
