// SPDX-License-Identifier: Apache-2.0
/// CanPoseSink: a PoseSink that writes each pose as the CAN frame set of docs/can.md on any CanBus.
#pragma once

#include <cstdint>

#include "edgepose/codec/can_pose_codec.hpp"
#include "edgepose/hal/can_bus.hpp"
#include "edgepose/hal/pose_sink.hpp"

namespace edgepose::hal::socketcan {

/// Heartbeats and frames, beyond SinkStats.
struct CanSinkStats {
  std::uint64_t frames_sent = 0;         ///< pose frames the bus accepted
  std::uint64_t heartbeats_sent = 0;     ///< heartbeat frames the bus accepted (boot-up and stopped included)
  std::uint64_t heartbeat_failures = 0;  ///< heartbeats the bus refused
  std::uint64_t partial_sets = 0;        ///< publishes that failed after some frames went out
};

/// Sends every published pose as four frames (position_xy, position_z_status, angles,
/// quaternion) and a CANopen producer heartbeat (0x700 + node id). The bus is borrowed: the
/// caller configures and starts it first and keeps it alive while the sink is used.
///
/// Heartbeat: a boot-up frame (state 0x00) at start(), then "operational" (0x05) whenever
/// `heartbeat_period_ns` has passed, checked on each publish() and on service(now_ns), which
/// a runner calls from its loop so the heartbeat continues when no pose is published; a
/// "stopped" (0x04) frame at stop() (best effort). The counter in byte 1 increments per frame.
class CanPoseSink final : public PoseSink {
 public:
  struct Config {
    codec::CanPoseLayout layout;                     ///< node id and the angle convention
    std::int64_t heartbeat_period_ns = 1'000'000'000;  ///< CiA 301 producer heartbeat time; 0: no heartbeat
    std::int64_t send_timeout_ns = 5'000'000;          ///< per frame: how long a full tx queue may block
  };
  CanPoseSink(CanBus& bus, Config config) noexcept : bus_(&bus), config_(config) {}

  std::string_view backend() const noexcept override { return "can"; }
  SinkStats stats() const noexcept override { return stats_; }
  const CanSinkStats& can_stats() const noexcept { return can_stats_; }

  /// Sends a heartbeat if one is due at `now_ns` (host monotonic). Never allocates.
  /// Errors: invalid_state (not running), plus the bus's send errors (counted in heartbeat_failures).
  core::Status service(std::int64_t now_ns) noexcept;

 private:
  /// Errors: invalid_config (node id outside 1..127, quaternion as the angle convention,
  /// negative periods).
  core::Status on_configure() override;
  /// Errors: invalid_state (the bus is not running), the bus's errors for the boot-up frame.
  core::Status on_start() override;
  void on_stop() noexcept override;
  /// Errors: disconnected (bus off, interface down), io_error (any other bus failure, the
  /// bus's code named in the detail). A failure mid-set is counted in partial_sets; the
  /// consumer sees a torn set (sequence mismatch) and drops it.
  core::Status on_publish(const core::PoseMsg& pose) noexcept override;
  core::Status send_heartbeat(codec::CanNmtState state, std::int64_t now_ns) noexcept;

  CanBus* bus_;
  Config config_;
  std::uint8_t heartbeat_counter_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  SinkStats stats_;
  CanSinkStats can_stats_;
};

}  // namespace edgepose::hal::socketcan
