// SPDX-License-Identifier: Apache-2.0
/// The lines `edgepose bus-monitor` prints: one decoded Modbus map, CAN pose set or heartbeat, or
/// MAVLink message per line, as text for people or as one JSON object (--json).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "edgepose/codec/can_pose_codec.hpp"
#include "edgepose/codec/mavlink_frame.hpp"
#include "edgepose/codec/modbus_register_map.hpp"

namespace edgepose::tools::bus_monitor {

/// Names of the set `state` bits (docs/register-map.md "state bits"), space-separated.
std::string state_bit_names(std::uint16_t state);

/// One read of the register map, decoded with `config` (from the map's own encoding register).
std::string modbus_line(const codec::CellOutput& out, std::uint16_t status_register, const codec::RegisterMapConfig& config,
                        bool json);

/// Decoder health shown with every CAN pose set.
struct CanCounts {
  std::uint64_t torn_sets = 0;
  std::uint64_t malformed_frames = 0;
};
std::string can_pose_line(const codec::CanPoseReading& reading, std::uint8_t node, const CanCounts& counts, bool json);
std::string can_heartbeat_line(const codec::CanHeartbeat& heartbeat, std::uint8_t node, bool json);

/// One verified MAVLink frame of a known message (HEARTBEAT, ODOMETRY, VISION_POSITION_ESTIMATE).
std::string mavlink_line(const codec::mavlink::FrameHeader& header, const codec::mavlink::Message& message, bool json);

/// Names for enum values a bus carries ("LOCAL_FRD", "ACTIVE", "operational"); numbers as text otherwise.
std::string mav_frame_name(std::uint8_t frame);
std::string mav_state_name(std::uint8_t state);
std::string nmt_state_name(codec::CanNmtState state);
/// CanPoseFlag bits by name, space-separated ("" when none).
std::string can_flag_names(std::uint8_t flags);

}  // namespace edgepose::tools::bus_monitor
