// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/socketcan/can_pose_sink.hpp"

#include "edgepose/core/time.hpp"

namespace edgepose::hal::socketcan {

using core::Errc;
using core::fail;
using core::make_error;

core::Status CanPoseSink::on_configure() {
  if (!codec::is_valid(config_.layout)) {
    return fail(make_error(Errc::invalid_config, "can_sink", "node_id %u outside 1..127 or angle convention %s is not three angles",
                           unsigned{config_.layout.node_id}, core::to_string(config_.layout.angles).data()));
  }
  if (config_.heartbeat_period_ns < 0 || config_.send_timeout_ns < 0) {
    return fail(make_error(Errc::invalid_config, "can_sink", "heartbeat_period_ns and send_timeout_ns must be >= 0"));
  }
  return {};
}

core::Status CanPoseSink::on_start() {
  if (bus_->state() != LifecycleState::running) {
    return fail(make_error(Errc::invalid_state, "can_sink", "the CAN bus (%s) is not running: start it first", bus_->backend().data()));
  }
  if (config_.heartbeat_period_ns == 0) return {};
  const std::int64_t now = core::monotonic_now_ns();
  EDGEPOSE_TRY(send_heartbeat(codec::CanNmtState::boot_up, now));
  next_heartbeat_ns_ = now + config_.heartbeat_period_ns;
  return {};
}

void CanPoseSink::on_stop() noexcept {
  if (config_.heartbeat_period_ns > 0) (void)send_heartbeat(codec::CanNmtState::stopped, core::monotonic_now_ns());
}

core::Status CanPoseSink::send_heartbeat(codec::CanNmtState state, std::int64_t now_ns) noexcept {
  const CanFrame frame = codec::encode_heartbeat(config_.layout, state, heartbeat_counter_);
  if (auto sent = bus_->send(frame, config_.send_timeout_ns); !sent) {
    ++can_stats_.heartbeat_failures;
    // Try again at the next chance rather than a whole period later.
    return fail(sent.error());
  }
  ++heartbeat_counter_;
  ++can_stats_.heartbeats_sent;
  next_heartbeat_ns_ = now_ns + config_.heartbeat_period_ns;
  return {};
}

core::Status CanPoseSink::service(std::int64_t now_ns) noexcept {
  EDGEPOSE_TRY(require_running("CanPoseSink::service"));
  if (config_.heartbeat_period_ns == 0 || now_ns < next_heartbeat_ns_) return {};
  return send_heartbeat(codec::CanNmtState::operational, now_ns);
}

core::Status CanPoseSink::on_publish(const core::PoseMsg& pose) noexcept {
  const codec::CanPoseFrames frames = codec::encode_pose(pose, config_.layout);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    auto sent = bus_->send(frames[i], config_.send_timeout_ns);
    if (!sent) {
      ++stats_.failed;
      if (i > 0) ++can_stats_.partial_sets;
      const core::Error& e = sent.error();
      if (e.code == Errc::disconnected) return fail(e);
      return fail(make_error(Errc::io_error, "can_sink", "frame 0x%X of pose %llu: %s (%s)", frames[i].id,
                             static_cast<unsigned long long>(pose.sequence), core::to_string(e.code).data(), e.message().data()));
    }
    ++can_stats_.frames_sent;
  }
  ++stats_.published;
  // The heartbeat rides along when due; its failure is counted, not the pose's.
  if (config_.heartbeat_period_ns > 0) {
    const std::int64_t now = core::monotonic_now_ns();
    if (now >= next_heartbeat_ns_) (void)send_heartbeat(codec::CanNmtState::operational, now);
  }
  return {};
}

}  // namespace edgepose::hal::socketcan
