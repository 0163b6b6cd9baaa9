// SPDX-License-Identifier: Apache-2.0
/// MavlinkPoseSink: publishes poses as MAVLink 2 ODOMETRY or VISION_POSITION_ESTIMATE, with a HEARTBEAT.
#pragma once

#include <array>
#include <memory>

#include "edgepose/codec/mavlink_frame.hpp"
#include "edgepose/hal/clock.hpp"
#include "edgepose/hal/mavlink/byte_channel.hpp"
#include "edgepose/hal/mavlink/serial_channel.hpp"
#include "edgepose/hal/mavlink/udp_channel.hpp"
#include "edgepose/hal/pose_sink.hpp"

namespace edgepose::hal::mavlink {

enum class PoseMessage : std::uint8_t { odometry, vision_position_estimate };

/// The MAVLink side of the sink, shared by every channel.
struct MavlinkOptions {
  std::uint8_t system_id = 1;    ///< our MAVLink system: usually the vehicle's (the autopilot's sysid)
  std::uint8_t component_id = codec::mavlink::kMavCompIdVisualInertialOdometry;  ///< 197
  PoseMessage message = PoseMessage::odometry;
  std::int64_t heartbeat_period_ns = 1'000'000'000;  ///< HEARTBEAT at most this often; 0: none
  std::uint8_t estimator_type = codec::mavlink::kMavEstimatorTypeLidar;  ///< ODOMETRY.estimator_type
};

/// MAVLink-specific health, beside SinkStats.
struct MavlinkSinkStats {
  std::uint64_t heartbeats = 0;     ///< HEARTBEAT frames sent
  std::uint64_t resets = 0;         ///< times reset_counter was incremented
  std::uint64_t write_errors = 0;   ///< frames the channel failed to send (heartbeats included)
};

/// A usable pose (ok, degenerate) goes out as one frame, converted to FRD (docs/mavlink.md).
/// A pose that is not usable (no_target, lost, fault) is NOT sent: it is counted as dropped
/// and publish() succeeds, so no stale pose ever reaches the autopilot as valid; the HEARTBEAT
/// then reports MAV_STATE_CRITICAL. reset_counter increments when a usable pose follows a
/// non-usable one after the first usable pose (the estimate may have jumped). publish() sends a
/// HEARTBEAT first when one is due (at the first call, then every heartbeat_period_ns).
class MavlinkPoseSink : public PoseSink {
 public:
  /// `clock` (not owned) times the heartbeat; nullptr uses CLOCK_MONOTONIC.
  MavlinkPoseSink(MavlinkOptions options, std::unique_ptr<ByteChannel> channel, const Clock* clock = nullptr);

  std::string_view backend() const noexcept override;
  SinkStats stats() const noexcept override { return stats_; }
  MavlinkSinkStats mavlink_stats() const noexcept { return mavlink_stats_; }
  ByteChannel& channel() noexcept { return *channel_; }

 protected:
  core::Status on_configure() override;
  core::Status on_start() override;
  void on_stop() noexcept override;
  /// Errors: whatever ByteChannel::write returns (timeout, disconnected, io_error), counted in
  /// stats().failed; invalid_argument if a frame cannot be encoded (not expected).
  core::Status on_publish(const core::PoseMsg& pose) noexcept override;

 private:
  core::Status send_heartbeat_if_due() noexcept;
  template <typename Msg>
  core::Status send(const Msg& message) noexcept;

  MavlinkOptions options_;
  std::unique_ptr<ByteChannel> channel_;
  SteadyClock steady_clock_;
  const Clock* clock_;
  std::array<std::uint8_t, codec::mavlink::kMaxFrameBytes> frame_{};
  std::uint8_t seq_ = 0;
  std::uint8_t reset_counter_ = 0;
  bool sent_usable_ = false;     // a usable pose went out since start()
  bool last_usable_ = false;     // the last publish() had a usable pose
  bool seen_any_ = false;        // publish() was called since start()
  std::int64_t next_heartbeat_ns_ = 0;
  SinkStats stats_;
  MavlinkSinkStats mavlink_stats_;
};

/// MavlinkPoseSink over UDP (the board file's `mavlink_udp` output).
class MavlinkUdpPoseSink final : public MavlinkPoseSink {
 public:
  struct Config {
    MavlinkOptions mavlink;
    UdpChannel::Config udp;
  };
  explicit MavlinkUdpPoseSink(const Config& config, const Clock* clock = nullptr);
  /// The local UDP port (after configure()).
  std::uint16_t bound_port() const noexcept { return udp_->bound_port(); }

 private:
  UdpChannel* udp_;
};

/// MavlinkPoseSink over a serial line (the board file's `mavlink_serial` output).
class MavlinkSerialPoseSink final : public MavlinkPoseSink {
 public:
  struct Config {
    MavlinkOptions mavlink;
    SerialChannel::Config serial;
  };
  explicit MavlinkSerialPoseSink(const Config& config, const Clock* clock = nullptr);
};

}  // namespace edgepose::hal::mavlink
