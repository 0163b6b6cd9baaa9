// SPDX-License-Identifier: Apache-2.0
/// ModbusCellSink: a PoseSink that keeps a robot cell's register map (docs/register-map.md) on
/// any ModbusLink (TCP/RTU server, or a PLC's registers in client mode) and serves the
/// trigger / result-valid / ack / clear handshake, heartbeats and the stale-pose watchdog.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "edgepose/codec/modbus_register_map.hpp"
#include "edgepose/hal/clock.hpp"
#include "edgepose/hal/modbus_link.hpp"
#include "edgepose/hal/pose_sink.hpp"
#include "serviced_output.hpp"

namespace edgepose::tools {

struct ModbusCellConfig {
  codec::RegisterMapConfig map;
  bool triggered = false;               ///< else continuous: every result is published
  int trigger_timeout_ms = 2000;        ///< a trigger with no fresh result by then is answered `timeout`
  int max_pose_age_ms = 500;            ///< POSE_VALID drops when the last pose is older than this
  int peer_heartbeat_timeout_ms = 0;    ///< PEER_LOST when heartbeat_in has not changed for this long; 0: not watched
  std::uint16_t firmware_version = 0;   ///< major << 8 | minor
};

/// Threads: publish() runs on the runner's thread, service() on its service thread; both
/// take one internal mutex (never held across the link's poll). Nothing allocates after
/// configure().
class ModbusCellSink final : public hal::PoseSink, public ServicedOutput {
 public:
  ModbusCellSink(std::unique_ptr<hal::ModbusLink> link, ModbusCellConfig config, const hal::Clock& clock);

  std::string_view backend() const noexcept override { return link_->backend(); }
  hal::SinkStats stats() const noexcept override;

  /// Serves peers for up to poll_timeout_ns; then, at most every 5 ms (a client-mode link
  /// reaches the PLC over the network for this), acts on the command registers (trigger,
  /// ack, clear, next object), trigger timeouts, heartbeats and the pose-age watchdog.
  /// Errors: invalid_state (not running), the link's poll/read/write errors (counted).
  core::Status service(std::int64_t poll_timeout_ns) noexcept override;
  bool waits_in_service() const noexcept override { return true; }
  /// Runner counters shown in the health registers.
  void set_health(const codec::CellHealth& health) noexcept override;
  hal::ModbusLink& link() noexcept { return *link_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  void on_stop() noexcept override;
  core::Status on_publish(const core::PoseMsg& pose) noexcept override;

  void act_on_commands(const codec::CellCommands& cmd, std::int64_t now) noexcept;
  void show_result(const core::PoseMsg& pose, std::uint16_t acquisition_id, std::int64_t now) noexcept;
  void show_status(codec::CellStatus status) noexcept;
  core::Status write_map() noexcept;  // the read-only block in one write_registers call

  std::unique_ptr<hal::ModbusLink> link_;
  ModbusCellConfig config_;
  const hal::Clock& clock_;
  mutable std::mutex mutex_;
  std::vector<std::uint16_t> map_;  // whole map, offset 0 first; sized at configure
  codec::CellOutput out_;
  hal::SinkStats stats_;
  codec::CellCommands last_cmd_;
  bool first_commands_ = true;   // the first read sets the edge reference, acts on nothing
  bool busy_ = false;
  std::uint16_t pending_id_ = 0;
  std::int64_t trigger_ns_ = 0;
  std::int64_t last_pose_ns_ = 0;   // when the shown usable pose was published; 0: none
  std::int64_t heartbeat_ns_ = 0;   // next heartbeat_out increment
  std::int64_t peer_seen_ns_ = 0;   // last change of heartbeat_in
  std::int64_t next_commands_ns_ = 0;  // next read of the command block
};

}  // namespace edgepose::tools
