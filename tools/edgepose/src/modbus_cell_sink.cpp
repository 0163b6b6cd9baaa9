// SPDX-License-Identifier: Apache-2.0
#include "modbus_cell_sink.hpp"

#include "edgepose/core/time.hpp"

namespace edgepose::tools {

namespace reg = codec::reg;
using codec::CellStatus;

namespace {
constexpr std::int64_t kHeartbeatPeriodNs = core::kNsPerMs * 1000;  // ROBOT_CELL.md: about 1 Hz
constexpr std::int64_t kCommandPeriodNs = core::kNsPerMs * 5;

CellStatus cell_status(core::PoseStatus s) noexcept {
  switch (s) {
    case core::PoseStatus::ok: return CellStatus::ok;
    case core::PoseStatus::no_target: return CellStatus::no_object;
    case core::PoseStatus::degenerate: return CellStatus::degenerate;
    case core::PoseStatus::lost: return CellStatus::no_data;
    case core::PoseStatus::fault: return CellStatus::fault;
  }
  return CellStatus::fault;
}

// A 0 -> 1 transition of a control bit since the last read.
bool rose(std::uint16_t before, std::uint16_t now, std::uint16_t bit) noexcept {
  return (now & bit) != 0 && (before & bit) == 0;
}

void set_bit(std::uint16_t& state, std::uint16_t bit, bool on) noexcept {
  state = static_cast<std::uint16_t>(on ? (state | bit) : (state & ~bit));
}
}  // namespace

ModbusCellSink::ModbusCellSink(std::unique_ptr<hal::ModbusLink> link, ModbusCellConfig config, const hal::Clock& clock)
    : link_(std::move(link)), config_(config), clock_(clock) {}

hal::SinkStats ModbusCellSink::stats() const noexcept {
  std::lock_guard lock(mutex_);
  return stats_;
}

core::Status ModbusCellSink::on_configure() {
  EDGEPOSE_TRY(link_->configure());
  map_.assign(codec::register_count(config_.map), 0);
  out_ = {};
  out_.firmware_version = config_.firmware_version;
  out_.status = CellStatus::no_result;
  set_bit(out_.state, reg::kStContinuous, !config_.triggered);
  return {};
}

core::Status ModbusCellSink::on_start() {
  EDGEPOSE_TRY(link_->start());
  std::lock_guard lock(mutex_);
  const std::int64_t now = clock_.now_ns();
  first_commands_ = true;
  busy_ = false;
  last_pose_ns_ = 0;
  heartbeat_ns_ = now + kHeartbeatPeriodNs;
  peer_seen_ns_ = now;
  next_commands_ns_ = now;
  set_bit(out_.state, reg::kStReady, true);
  return write_map();
}

void ModbusCellSink::on_stop() noexcept {
  {
    std::lock_guard lock(mutex_);
    out_.state = static_cast<std::uint16_t>(out_.state & reg::kStContinuous);  // not ready, nothing valid
    (void)write_map();
  }
  (void)link_->stop();
}

void ModbusCellSink::set_health(const codec::CellHealth& health) noexcept {
  std::lock_guard lock(mutex_);
  const hal::ModbusStats link = link_->stats();
  out_.health = health;
  out_.health.requests = static_cast<std::uint32_t>(link.peer_requests);
  out_.health.rejected = static_cast<std::uint32_t>(link.rejected);
}

void ModbusCellSink::show_status(CellStatus status) noexcept {
  out_.status = status;
  out_.object_count = 0;
  out_.object_index = 0;
  set_bit(out_.state, reg::kStPoseValid, false);
  last_pose_ns_ = 0;
}

void ModbusCellSink::show_result(const core::PoseMsg& pose, std::uint16_t acquisition_id, std::int64_t now) noexcept {
  ++out_.sequence;
  out_.acquisition_id = acquisition_id;
  out_.degenerate_axes = pose.degenerate_axes;
  out_.quality = pose.quality;
  out_.capture_time_ms = static_cast<std::uint32_t>(pose.t_capture_ns / core::kNsPerMs);
  out_.latency_us = static_cast<std::uint32_t>(std::max<std::int64_t>(pose.latency_ns, 0) / 1000);
  set_bit(out_.state, reg::kStResultReady, true);
  set_bit(out_.state, reg::kStFault, pose.status == core::PoseStatus::fault);
  if (!pose.usable()) {
    show_status(cell_status(pose.status));
    return;
  }
  out_.status = cell_status(pose.status);
  out_.pose = codec::to_fields(pose.T_parent_child, config_.map.pose);
  out_.object_count = 1;  // one object per result until a multi-object estimator publishes sets
  out_.object_index = 0;
  set_bit(out_.state, reg::kStPoseValid, true);
  last_pose_ns_ = now;
}

core::Status ModbusCellSink::on_publish(const core::PoseMsg& pose) noexcept {
  std::lock_guard lock(mutex_);
  const std::int64_t now = clock_.now_ns();
  set_bit(out_.state, reg::kStReady, pose.status != core::PoseStatus::fault);
  if (!config_.triggered) {
    // Continuous: every estimate is a result; status-only messages (lost, fault) only change
    // the status and withdraw the pose.
    if (pose.status == core::PoseStatus::lost) {
      show_status(CellStatus::no_data);
    } else {
      show_result(pose, 0, now);
    }
  } else if (busy_ && pose.status != core::PoseStatus::lost) {
    // The answer to a trigger is the first estimate from input acquired after it (publish
    // time minus the pipeline's latency is the acquisition time on the host clock).
    if (now - pose.latency_ns >= trigger_ns_ || pose.status == core::PoseStatus::fault) {
      busy_ = false;
      set_bit(out_.state, reg::kStBusy, false);
      show_result(pose, pending_id_, now);
    }
  }
  const core::Status written = write_map();
  if (written) {
    ++stats_.published;
  } else {
    ++stats_.failed;
  }
  return written;
}

void ModbusCellSink::act_on_commands(const codec::CellCommands& cmd, std::int64_t now) noexcept {
  if (cmd.heartbeat_in != last_cmd_.heartbeat_in || first_commands_) peer_seen_ns_ = now;
  const std::uint16_t before = first_commands_ ? cmd.control : last_cmd_.control;
  first_commands_ = false;
  last_cmd_ = cmd;

  if (rose(before, cmd.control, reg::kCtlClear)) {
    busy_ = false;
    set_bit(out_.state, reg::kStBusy, false);
    set_bit(out_.state, reg::kStResultReady, false);
    show_status(CellStatus::no_result);
  }
  if (rose(before, cmd.control, reg::kCtlTrigger) && config_.triggered) {
    if (!busy_) {  // one request at a time: a trigger while busy is ignored
      busy_ = true;
      pending_id_ = cmd.trigger_id;
      trigger_ns_ = now;
      ++out_.health.triggers;
      set_bit(out_.state, reg::kStBusy, true);
      set_bit(out_.state, reg::kStTriggerAck, true);
      set_bit(out_.state, reg::kStResultReady, false);
      show_status(CellStatus::no_result);  // the previous answer is no longer the answer
    }
  }
  // TRIGGER_ACK: set when a trigger is accepted, held until the peer lowers TRIGGER.
  if ((cmd.control & reg::kCtlTrigger) == 0) set_bit(out_.state, reg::kStTriggerAck, false);
  if (rose(before, cmd.control, reg::kCtlResultAck)) set_bit(out_.state, reg::kStResultReady, false);
  if (rose(before, cmd.control, reg::kCtlNextObject) && out_.object_count > 0) {
    // Paging past the last object: nothing more to show.
    if (out_.object_index + 1u >= out_.object_count) show_status(CellStatus::no_object);
  }
}

core::Status ModbusCellSink::service(std::int64_t poll_timeout_ns) noexcept {
  EDGEPOSE_TRY(require_running("modbus_cell"));
  const core::Status polled = link_->poll(poll_timeout_ns);  // serves peers; the link guards its bank
  std::lock_guard lock(mutex_);
  const std::int64_t now = clock_.now_ns();
  if (now < next_commands_ns_) return polled;
  next_commands_ns_ = now + kCommandPeriodNs;
  std::array<std::uint16_t, reg::kCommandCount> block{};
  const core::Status read = link_->read_registers(config_.map.base_address, block);
  if (read) act_on_commands(codec::decode_commands(block), now);

  if (busy_ && now - trigger_ns_ > std::int64_t{config_.trigger_timeout_ms} * core::kNsPerMs) {
    busy_ = false;
    ++out_.health.trigger_timeouts;
    ++out_.sequence;
    out_.acquisition_id = pending_id_;
    set_bit(out_.state, reg::kStBusy, false);
    set_bit(out_.state, reg::kStResultReady, true);
    show_status(CellStatus::timeout);
  }
  if (last_pose_ns_ != 0 && now - last_pose_ns_ > std::int64_t{config_.max_pose_age_ms} * core::kNsPerMs) {
    // Never a stale pose marked valid: the status says why it went.
    show_status(CellStatus::no_data);
  }
  if (now >= heartbeat_ns_) {
    ++out_.heartbeat_out;
    heartbeat_ns_ += kHeartbeatPeriodNs;
    if (heartbeat_ns_ <= now) heartbeat_ns_ = now + kHeartbeatPeriodNs;
  }
  set_bit(out_.state, reg::kStPeerLost,
          config_.peer_heartbeat_timeout_ms > 0 &&
              now - peer_seen_ns_ > std::int64_t{config_.peer_heartbeat_timeout_ms} * core::kNsPerMs);
  const core::Status written = write_map();
  if (!polled) return polled;
  if (!read) return read;
  return written;
}

core::Status ModbusCellSink::write_map() noexcept {
  if (!codec::encode_output(out_, config_.map, map_)) {
    show_status(CellStatus::out_of_range);
    (void)codec::encode_output(out_, config_.map, map_);
  }
  const std::span<const std::uint16_t> block = std::span<const std::uint16_t>(map_).subspan(reg::kCommandCount);
  return link_->write_registers(static_cast<std::uint16_t>(config_.map.base_address + reg::kCommandCount), block);
}

}  // namespace edgepose::tools
