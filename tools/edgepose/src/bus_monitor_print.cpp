// SPDX-License-Identifier: Apache-2.0
#include "bus_monitor_print.hpp"

#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <span>
#include <variant>

#include <Eigen/Geometry>

#include "edgepose/core/rotation.hpp"
#include "json_line.hpp"

namespace edgepose::tools::bus_monitor {

namespace mav = codec::mavlink;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

[[gnu::format(printf, 2, 3)]] void appendf(std::string& out, const char* fmt, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n > 0) out.append(buf, std::min(static_cast<std::size_t>(n), sizeof buf - 1));
}

/// A JSON array of numbers, formatted like JsonLine's numbers (%.9g, null for NaN/inf).
std::string json_array(std::span<const double> values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    if (std::isfinite(values[i])) {
      appendf(out, "%.9g", values[i] == 0.0 ? 0.0 : values[i]);  // no "-0"
    } else {
      out += "null";
    }
  }
  return out + "]";
}

/// A JSON array of strings from a space-separated list of names.
std::string json_names(std::string_view names) {
  std::string out = "[";
  std::size_t start = 0;
  while (start < names.size()) {
    std::size_t end = names.find(' ', start);
    if (end == std::string_view::npos) end = names.size();
    if (out.size() > 1) out += ", ";
    out += JsonLine::quote(names.substr(start, end - start));
    start = end + 1;
  }
  return out + "]";
}

void append_values(std::string& out, std::span<const double> values) {
  for (const double v : values) appendf(out, " %.6g", v == 0.0 ? 0.0 : v);
}

template <std::size_t N>
std::array<double, N> to_doubles(const std::array<float, N>& v) {
  std::array<double, N> d{};
  for (std::size_t i = 0; i < N; ++i) d[i] = v[i];
  return d;
}

/// Roll, pitch, yaw (rad) with R = Rz(yaw) Ry(pitch) Rx(roll), from a quaternion (w, x, y, z).
std::array<double, 3> rpy_from_quaternion(const std::array<double, 4>& q) {
  const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  if (quat.norm() < 1e-9) return {std::nan(""), std::nan(""), std::nan("")};
  // intrinsic Z-Y'-X'' gives (yaw, pitch, roll): R = Rz(u) Ry(v) Rx(w), core/rotation.hpp.
  const core::RotationValues zyx = core::to_convention(quat.normalized().toRotationMatrix(), core::RotationConvention::intrinsic_zyx);
  return {zyx[2], zyx[1], zyx[0]};
}

std::array<double, 3> deg(const std::array<double, 3>& rad) {
  return {rad[0] * kRadToDeg, rad[1] * kRadToDeg, rad[2] * kRadToDeg};
}

}  // namespace

std::string state_bit_names(std::uint16_t state) {
  static constexpr std::array<const char*, 8> kNames = {"READY",  "BUSY",  "RESULT_READY", "POSE_VALID",
                                                       "TRIGGER_ACK", "FAULT", "PEER_LOST", "CONTINUOUS"};
  std::string out;
  for (std::size_t bit = 0; bit < 16; ++bit) {
    if ((state & (1u << bit)) == 0) continue;
    if (!out.empty()) out += ' ';
    if (bit < kNames.size()) {
      out += kNames[bit];
    } else {
      appendf(out, "BIT%zu", bit);  // not in map version 1: shown, not hidden
    }
  }
  return out;
}

std::string modbus_line(const codec::CellOutput& out, std::uint16_t status_register, const codec::RegisterMapConfig& config,
                        bool json) {
  const std::string status = status_register <= 7 ? std::string(codec::to_string(out.status)) : "unknown";
  const std::string state = state_bit_names(out.state);
  const std::span<const double> position(out.pose.values.data(), 3);
  const std::span<const double> rotation(out.pose.values.data() + 3, core::value_count(config.pose.rotation));
  const bool quaternion = config.pose.rotation == core::RotationConvention::quaternion_wxyz;
  const bool pose_valid = (out.state & codec::reg::kStPoseValid) != 0;
  const codec::CellHealth& h = out.health;
  char firmware[16];
  std::snprintf(firmware, sizeof firmware, "%u.%u", out.firmware_version >> 8, out.firmware_version & 0xFFu);
  if (json) {
    JsonLine health;
    health.add("frames", std::uint64_t{h.frames}).add("source_timeouts", std::uint64_t{h.source_timeouts})
        .add("source_corrupt", std::uint64_t{h.source_corrupt}).add("watchdog_trips", std::uint64_t{h.watchdog_trips})
        .add("triggers", std::uint64_t{h.triggers}).add("trigger_timeouts", std::uint64_t{h.trigger_timeouts})
        .add("requests", std::uint64_t{h.requests}).add("rejected", std::uint64_t{h.rejected});
    JsonLine j;
    j.add("type", "modbus").add("seq", std::uint64_t{out.sequence}).add("status", status)
        .add("status_code", std::uint64_t{status_register}).add_raw("state", json_names(state))
        .add("state_bits", std::uint64_t{out.state}).add("pose_valid", pose_valid)
        .add("degenerate_axes", std::uint64_t{out.degenerate_axes}).add("acquisition_id", std::uint64_t{out.acquisition_id})
        .add("object_count", std::uint64_t{out.object_count}).add("object_index", std::uint64_t{out.object_index})
        .add("quality", static_cast<double>(out.quality)).add("capture_time_ms", std::uint64_t{out.capture_time_ms})
        .add("latency_us", std::uint64_t{out.latency_us}).add("heartbeat_out", std::uint64_t{out.heartbeat_out})
        .add("firmware", firmware).add("length_unit", codec::to_string(config.pose.length))
        .add("rotation_convention", core::to_string(config.pose.rotation))
        .add("angle_unit", quaternion ? "none" : codec::to_string(config.pose.angle))
        .add("number_format", codec::to_string(config.format)).add("word_order", codec::to_string(config.word_order))
        .add("position_decimals", std::uint64_t{config.position_decimals})
        .add("rotation_decimals", std::uint64_t{config.rotation_decimals})
        .add_raw("position", json_array(position)).add_raw("rotation", json_array(rotation)).add_raw("health", health.str());
    return j.str();
  }
  std::string line;
  appendf(line, "modbus seq %u %s [%s] acq %u object %u/%u quality %.4f latency %u us capture %u ms |", out.sequence,
          status.c_str(), state.c_str(), out.acquisition_id, out.object_index, out.object_count,
          static_cast<double>(out.quality), out.latency_us, out.capture_time_ms);
  line += " xyz";
  append_values(line, position);
  appendf(line, " %s | %s", codec::to_string(config.pose.length).data(), core::to_string(config.pose.rotation).data());
  append_values(line, rotation);
  if (!quaternion) appendf(line, " %s", codec::to_string(config.pose.angle).data());
  appendf(line, " | frames %u timeouts %u corrupt %u watchdog %u triggers %u trigger_timeouts %u requests %u rejected %u",
          h.frames, h.source_timeouts, h.source_corrupt, h.watchdog_trips, h.triggers, h.trigger_timeouts, h.requests,
          h.rejected);
  return line;
}

std::string nmt_state_name(codec::CanNmtState state) {
  switch (state) {
    case codec::CanNmtState::boot_up: return "boot_up";
    case codec::CanNmtState::stopped: return "stopped";
    case codec::CanNmtState::operational: return "operational";
    case codec::CanNmtState::pre_operational: return "pre_operational";
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(state));
  return buf;
}

std::string can_flag_names(std::uint8_t flags) {
  static constexpr std::array<const char*, 5> kNames = {"position_saturated", "rotation_saturated", "latency_saturated",
                                                       "not_finite", "quality_clamped"};
  std::string out;
  for (std::size_t bit = 0; bit < 8; ++bit) {
    if ((flags & (1u << bit)) == 0) continue;
    if (!out.empty()) out += ' ';
    if (bit < kNames.size()) {
      out += kNames[bit];
    } else {
      appendf(out, "bit%zu", bit);
    }
  }
  return out;
}

std::string can_pose_line(const codec::CanPoseReading& r, std::uint8_t node, const CanCounts& counts, bool json) {
  const std::array<double, 3> angles_deg = deg(r.angles_rad);
  const std::string flags = can_flag_names(r.flags);
  const std::string_view status = core::to_string(r.status);
  const std::string_view convention = core::to_string(r.angles_convention);
  if (json) {
    JsonLine j;
    j.add("type", "can_pose").add("node", std::uint64_t{node}).add("seq", std::uint64_t{r.sequence}).add("status", status)
        .add("degenerate_axes", std::uint64_t{r.degenerate_axes}).add("quality", r.quality)
        .add("latency_ms", static_cast<std::uint64_t>(r.latency_ms)).add("latency_saturated", r.latency_ms >= 255)
        .add_raw("flags", json_names(flags)).add_raw("position_m", json_array(r.position_m))
        .add("angles_convention", convention).add_raw("angles_deg", json_array(angles_deg))
        .add_raw("quaternion_wxyz", json_array(r.quaternion_wxyz)).add("torn_sets", counts.torn_sets)
        .add("malformed_frames", counts.malformed_frames);
    return j.str();
  }
  std::string line;
  appendf(line, "can node %u seq %u %s quality %.3f latency %d%s ms | xyz", node, r.sequence, status.data(), r.quality,
          r.latency_ms, r.latency_ms >= 255 ? "+" : "");
  append_values(line, r.position_m);
  appendf(line, " m | %s", convention.data());
  append_values(line, angles_deg);
  line += " deg | wxyz";
  append_values(line, r.quaternion_wxyz);
  if (!flags.empty()) appendf(line, " | flags %s", flags.c_str());
  appendf(line, " | torn %llu malformed %llu", static_cast<unsigned long long>(counts.torn_sets),
          static_cast<unsigned long long>(counts.malformed_frames));
  return line;
}

std::string can_heartbeat_line(const codec::CanHeartbeat& hb, std::uint8_t node, bool json) {
  const std::string state = nmt_state_name(hb.state);
  if (json) {
    JsonLine j;
    j.add("type", "can_heartbeat").add("node", std::uint64_t{node}).add("state", state)
        .add("state_code", std::uint64_t{static_cast<std::uint8_t>(hb.state)}).add("counter", std::uint64_t{hb.counter});
    return j.str();
  }
  std::string line;
  appendf(line, "can node %u heartbeat %s counter %u", node, state.c_str(), hb.counter);
  return line;
}

std::string mav_frame_name(std::uint8_t frame) {
  // MAV_FRAME values, common.xml.
  switch (frame) {
    case 1: return "LOCAL_NED";
    case 4: return "LOCAL_ENU";
    case mav::kMavFrameBodyFrd: return "BODY_FRD";
    case mav::kMavFrameLocalFrd: return "LOCAL_FRD";
    case 21: return "LOCAL_FLU";
    default: return "MAV_FRAME_" + std::to_string(frame);
  }
}

std::string mav_state_name(std::uint8_t state) {
  // MAV_STATE values, minimal.xml.
  static constexpr std::array<const char*, 9> kNames = {"UNINIT", "BOOT", "CALIBRATING", "STANDBY", "ACTIVE",
                                                       "CRITICAL", "EMERGENCY", "POWEROFF", "FLIGHT_TERMINATION"};
  return state < kNames.size() ? kNames[state] : "MAV_STATE_" + std::to_string(state);
}

namespace {

std::string heartbeat_line(const mav::FrameHeader& h, const mav::Heartbeat& m, bool json) {
  const std::string status = mav_state_name(m.system_status);
  if (json) {
    JsonLine j;
    j.add("type", "heartbeat").add("sysid", std::uint64_t{h.sysid}).add("compid", std::uint64_t{h.compid})
        .add("seq", std::uint64_t{h.seq}).add("mav_type", std::uint64_t{m.type}).add("autopilot", std::uint64_t{m.autopilot})
        .add("base_mode", std::uint64_t{m.base_mode}).add("custom_mode", std::uint64_t{m.custom_mode})
        .add("system_status", status).add("mavlink_version", std::uint64_t{m.mavlink_version});
    return j.str();
  }
  std::string line;
  appendf(line, "mavlink %u/%u seq %u HEARTBEAT type %u autopilot %u status %s", h.sysid, h.compid, h.seq, m.type,
          m.autopilot, status.c_str());
  return line;
}

std::string odometry_line(const mav::FrameHeader& h, const mav::Odometry& m, bool json) {
  const std::array<double, 3> position = {m.x, m.y, m.z};
  const std::array<double, 4> q = to_doubles(m.q);
  const std::array<double, 3> rpy = rpy_from_quaternion(q);
  const bool covariance_known = !std::isnan(m.pose_covariance[0]);
  if (json) {
    JsonLine j;
    j.add("type", "odometry").add("sysid", std::uint64_t{h.sysid}).add("compid", std::uint64_t{h.compid})
        .add("seq", std::uint64_t{h.seq}).add("time_usec", m.time_usec).add("frame_id", std::uint64_t{m.frame_id})
        .add("frame", mav_frame_name(m.frame_id)).add("child_frame_id", std::uint64_t{m.child_frame_id})
        .add("child_frame", mav_frame_name(m.child_frame_id)).add_raw("position", json_array(position))
        .add_raw("q", json_array(q)).add_raw("rpy_rad", json_array(rpy)).add("covariance_known", covariance_known)
        .add("reset_counter", std::uint64_t{m.reset_counter}).add("estimator_type", std::uint64_t{m.estimator_type})
        .add("quality", static_cast<double>(m.quality));
    return j.str();
  }
  std::string line;
  appendf(line, "mavlink %u/%u seq %u ODOMETRY %s/%s t %llu us | xyz", h.sysid, h.compid, h.seq,
          mav_frame_name(m.frame_id).c_str(), mav_frame_name(m.child_frame_id).c_str(),
          static_cast<unsigned long long>(m.time_usec));
  append_values(line, position);
  line += " m | wxyz";
  append_values(line, q);
  line += " | rpy";
  append_values(line, deg(rpy));
  appendf(line, " deg | reset %u estimator %u quality %d%s", m.reset_counter, m.estimator_type, m.quality,
          covariance_known ? "" : " | no covariance");
  return line;
}

std::string vision_line(const mav::FrameHeader& h, const mav::VisionPositionEstimate& m, bool json) {
  const std::array<double, 3> position = {m.x, m.y, m.z};
  const std::array<double, 3> rpy = {m.roll, m.pitch, m.yaw};
  const bool covariance_known = !std::isnan(m.covariance[0]);
  if (json) {
    JsonLine j;
    j.add("type", "vision_position_estimate").add("sysid", std::uint64_t{h.sysid}).add("compid", std::uint64_t{h.compid})
        .add("seq", std::uint64_t{h.seq}).add("usec", m.usec).add_raw("position", json_array(position))
        .add_raw("rpy_rad", json_array(rpy)).add("covariance_known", covariance_known)
        .add("reset_counter", std::uint64_t{m.reset_counter});
    return j.str();
  }
  std::string line;
  appendf(line, "mavlink %u/%u seq %u VISION_POSITION_ESTIMATE t %llu us | xyz", h.sysid, h.compid, h.seq,
          static_cast<unsigned long long>(m.usec));
  append_values(line, position);
  line += " m | rpy";
  append_values(line, deg(rpy));
  appendf(line, " deg | reset %u%s", m.reset_counter, covariance_known ? "" : " | no covariance");
  return line;
}

}  // namespace

std::string mavlink_line(const mav::FrameHeader& header, const mav::Message& message, bool json) {
  return std::visit(
      [&](const auto& m) -> std::string {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, mav::Heartbeat>) {
          return heartbeat_line(header, m, json);
        } else if constexpr (std::is_same_v<T, mav::Odometry>) {
          return odometry_line(header, m, json);
        } else {
          return vision_line(header, m, json);
        }
      },
      message);
}

}  // namespace edgepose::tools::bus_monitor
