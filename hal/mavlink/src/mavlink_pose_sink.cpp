// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mavlink/mavlink_pose_sink.hpp"

#include "edgepose/codec/mavlink_pose.hpp"

namespace edgepose::hal::mavlink {

namespace mav = codec::mavlink;
using core::Errc;
using core::fail;
using core::make_error;

MavlinkPoseSink::MavlinkPoseSink(MavlinkOptions options, std::unique_ptr<ByteChannel> channel, const Clock* clock)
    : options_(options), channel_(std::move(channel)), clock_(clock != nullptr ? clock : &steady_clock_) {}

std::string_view MavlinkPoseSink::backend() const noexcept {
  return channel_->kind() == "serial" ? "mavlink-serial" : "mavlink-udp";
}

core::Status MavlinkPoseSink::on_configure() {
  if (options_.system_id == 0) {
    return fail(make_error(Errc::invalid_config, "mavlink", "system_id 0 is the broadcast id: use 1..255"));
  }
  if (options_.heartbeat_period_ns < 0) {
    return fail(make_error(Errc::invalid_config, "mavlink", "heartbeat_period must be >= 0 (0: no heartbeat)"));
  }
  channel_->close();
  return channel_->open();
}

core::Status MavlinkPoseSink::on_start() {
  sent_usable_ = last_usable_ = seen_any_ = false;
  next_heartbeat_ns_ = clock_->now_ns();  // the first publish() sends one
  return {};
}

void MavlinkPoseSink::on_stop() noexcept {}

template <typename Msg>
core::Status MavlinkPoseSink::send(const Msg& message) noexcept {
  mav::FrameHeader header;
  header.seq = seq_;
  header.sysid = options_.system_id;
  header.compid = options_.component_id;
  auto size = mav::encode_message(header, message, frame_);
  if (!size) return fail(size.error());
  ++seq_;  // counts frames attempted: a gap at the receiver shows a lost or failed frame
  if (auto w = channel_->write({frame_.data(), *size}); !w) {
    ++mavlink_stats_.write_errors;
    return w;
  }
  return {};
}

core::Status MavlinkPoseSink::send_heartbeat_if_due() noexcept {
  if (options_.heartbeat_period_ns == 0) return {};
  const std::int64_t now = clock_->now_ns();
  if (now < next_heartbeat_ns_) return {};
  next_heartbeat_ns_ = now + options_.heartbeat_period_ns;
  mav::Heartbeat hb;
  hb.system_status = !seen_any_ ? mav::kMavStateStandby : last_usable_ ? mav::kMavStateActive : mav::kMavStateCritical;
  EDGEPOSE_TRY(send(hb));
  ++mavlink_stats_.heartbeats;
  return {};
}

core::Status MavlinkPoseSink::on_publish(const core::PoseMsg& pose) noexcept {
  const bool usable = pose.usable();
  seen_any_ = true;
  if (usable && sent_usable_ && !last_usable_) {
    ++reset_counter_;  // re-initialisation: the estimate may have jumped (wraps at 255, as MAVLink's does)
    ++mavlink_stats_.resets;
  }
  last_usable_ = usable;
  if (auto hb = send_heartbeat_if_due(); !hb) {
    ++stats_.failed;
    return hb;
  }
  if (!usable) {
    ++stats_.dropped;  // never a stale pose marked valid
    return {};
  }
  const core::Status sent = options_.message == PoseMessage::odometry
                                ? send(mav::to_odometry(pose, reset_counter_, options_.estimator_type))
                                : send(mav::to_vision_position_estimate(pose, reset_counter_));
  if (!sent) {
    ++stats_.failed;
    return sent;
  }
  sent_usable_ = true;
  ++stats_.published;
  return {};
}

MavlinkUdpPoseSink::MavlinkUdpPoseSink(const Config& config, const Clock* clock)
    : MavlinkPoseSink(config.mavlink, std::make_unique<UdpChannel>(config.udp), clock) {
  udp_ = static_cast<UdpChannel*>(&channel());
}

MavlinkSerialPoseSink::MavlinkSerialPoseSink(const Config& config, const Clock* clock)
    : MavlinkPoseSink(config.mavlink, std::make_unique<SerialChannel>(config.serial), clock) {}

}  // namespace edgepose::hal::mavlink
