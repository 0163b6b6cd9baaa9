// SPDX-License-Identifier: Apache-2.0
/// The Modbus register map a PLC or robot reads: command block (peer-writable), identity,
/// handshake state, result header, health counters and the pose. docs/register-map.md is
/// the user-facing table; this header is the single source of the offsets.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "edgepose/codec/modbus_words.hpp"
#include "edgepose/codec/pose_fields.hpp"

namespace edgepose::codec {

/// How the pose values are written: IEEE float32 in two registers, or scaled integers
/// (int32 in two registers, int16 in one) with a fixed number of decimals.
enum class NumberFormat : std::uint8_t { float32 = 0, int32 = 1, int16 = 2 };
std::string_view to_string(NumberFormat f) noexcept;
std::optional<NumberFormat> parse_number_format(std::string_view name) noexcept;  ///< "float32" | "int32" | "int16"

/// Offsets from the configured base address (0-based register numbers).
namespace reg {
// Command block: the only registers a peer may write.
inline constexpr std::uint16_t kHeartbeatIn = 0;    ///< peer increments about once a second
inline constexpr std::uint16_t kControl = 1;        ///< control bits (kCtl*), acted on at 0 -> 1 edges
inline constexpr std::uint16_t kTriggerId = 2;      ///< acquisition id the peer sends with a trigger
inline constexpr std::uint16_t kCommandCount = 3;   ///< peer-writable registers [0, 3)
// Offset 3 is reserved (reads 0, refuses writes) so that 32-bit values start at even offsets.
// Read-only from here.
inline constexpr std::uint16_t kMagic = 4;             ///< 0x4550 ("EP")
inline constexpr std::uint16_t kMapVersion = 5;
inline constexpr std::uint16_t kFirmwareVersion = 6;   ///< major << 8 | minor
inline constexpr std::uint16_t kEncoding = 7;          ///< encoding_descriptor()
inline constexpr std::uint16_t kHeartbeatOut = 8;      ///< increments once a second while running
inline constexpr std::uint16_t kState = 9;             ///< state bits (kSt*)
inline constexpr std::uint16_t kStatus = 10;           ///< CellStatus
inline constexpr std::uint16_t kDegenerateAxes = 11;   ///< bit i: axis i of [tx ty tz rx ry rz] unconstrained
inline constexpr std::uint16_t kSequence = 12;         ///< u32: increments per result
inline constexpr std::uint16_t kAcquisitionId = 14;    ///< trigger id the result answers (continuous: 0)
inline constexpr std::uint16_t kObjectCount = 15;
inline constexpr std::uint16_t kObjectIndex = 16;
inline constexpr std::uint16_t kQuality = 17;          ///< 0..10000 (quality x 10^4)
inline constexpr std::uint16_t kCaptureTimeMs = 18;    ///< u32: host monotonic ms, wraps after 49 days
inline constexpr std::uint16_t kLatencyUs = 20;        ///< u32: capture to publish
inline constexpr std::uint16_t kHealth = 22;           ///< 8 x u32, in CellHealth order
inline constexpr std::uint16_t kPose = 38;             ///< x y z then 3 or 4 rotation values
inline constexpr std::uint16_t kMagicValue = 0x4550;
inline constexpr std::uint16_t kMapVersionValue = 1;

inline constexpr std::uint16_t kCtlTrigger = 1u << 0;
inline constexpr std::uint16_t kCtlResultAck = 1u << 1;
inline constexpr std::uint16_t kCtlClear = 1u << 2;
inline constexpr std::uint16_t kCtlNextObject = 1u << 3;

inline constexpr std::uint16_t kStReady = 1u << 0;        ///< running, input fresh
inline constexpr std::uint16_t kStBusy = 1u << 1;         ///< trigger accepted, result pending
inline constexpr std::uint16_t kStResultReady = 1u << 2;  ///< a new result is in the registers (until acked)
inline constexpr std::uint16_t kStPoseValid = 1u << 3;    ///< the pose registers hold a fresh usable pose
inline constexpr std::uint16_t kStTriggerAck = 1u << 4;   ///< trigger seen; stays while TRIGGER stays high
inline constexpr std::uint16_t kStFault = 1u << 5;
inline constexpr std::uint16_t kStPeerLost = 1u << 6;     ///< peer heartbeat has not changed in time
inline constexpr std::uint16_t kStContinuous = 1u << 7;   ///< continuous mode (else triggered)
}  // namespace reg

/// What the status register says about the result. Only ok and degenerate carry a pose.
enum class CellStatus : std::uint16_t {
  ok = 0,
  no_object = 1,     ///< sensor fine, nothing found (PoseStatus::no_target)
  degenerate = 2,    ///< pose usable, some axes unconstrained (see kDegenerateAxes)
  no_data = 3,       ///< no fresh input (source stalled or tracking lost)
  timeout = 4,       ///< a trigger got no result in time
  fault = 5,         ///< the pipeline failed
  no_result = 6,     ///< nothing yet, or cleared by the peer
  out_of_range = 7,  ///< a pose value does not fit the configured integer format
};
std::string_view to_string(CellStatus s) noexcept;

struct RegisterMapConfig {
  PoseEncoding pose;
  NumberFormat format = NumberFormat::float32;
  WordOrder word_order = WordOrder::abcd;
  std::uint8_t position_decimals = 0;  ///< integer formats: register = round(value * 10^d), d <= 7
  std::uint8_t rotation_decimals = 0;
  std::uint16_t base_address = 0;      ///< offset 0 of the map is this register number
};

/// Registers the map spans from the base address (38 + 7 values x words per value).
std::uint16_t register_count(const RegisterMapConfig& config) noexcept;
/// The kEncoding register: bits 0-2 rotation convention, 3 mm, 4 deg, 5-6 number format,
/// 8-9 word order, 10-12 position decimals, 13-15 rotation decimals. A reader can decode the
/// rest of the map from this one register.
std::uint16_t encoding_descriptor(const RegisterMapConfig& config) noexcept;
/// Inverse (base address 0); nullopt for values no encoder writes.
std::optional<RegisterMapConfig> decode_encoding_descriptor(std::uint16_t descriptor) noexcept;

/// Health counters, in register order (each u32, wrapping).
struct CellHealth {
  std::uint32_t frames = 0;            ///< inputs estimated
  std::uint32_t source_timeouts = 0;
  std::uint32_t source_corrupt = 0;    ///< inputs rejected as malformed
  std::uint32_t watchdog_trips = 0;    ///< stalls the runner's watchdog reported
  std::uint32_t triggers = 0;          ///< triggers accepted
  std::uint32_t trigger_timeouts = 0;  ///< triggers answered with status timeout
  std::uint32_t requests = 0;          ///< Modbus requests served
  std::uint32_t rejected = 0;          ///< Modbus requests refused (exception or dropped)
};

/// Everything in the read-only part of the map.
struct CellOutput {
  std::uint16_t firmware_version = 0;
  std::uint16_t heartbeat_out = 0;
  std::uint16_t state = 0;
  CellStatus status = CellStatus::no_result;
  std::uint8_t degenerate_axes = 0;
  std::uint32_t sequence = 0;
  std::uint16_t acquisition_id = 0;
  std::uint16_t object_count = 0;
  std::uint16_t object_index = 0;
  float quality = 0;
  std::uint32_t capture_time_ms = 0;
  std::uint32_t latency_us = 0;
  CellHealth health;
  PoseFields pose;  ///< in the configured units and convention; ignored unless the status carries a pose
};

struct CellCommands {
  std::uint16_t heartbeat_in = 0;
  std::uint16_t control = 0;
  std::uint16_t trigger_id = 0;
};

/// Writes the read-only registers [kMagic, register_count) of `map` (which holds the whole map,
/// offset 0 first). Statuses without a pose zero the pose registers. Returns false, and zeroes
/// the pose registers, when a pose value does not fit the integer format; the caller then
/// reports CellStatus::out_of_range. `map` must hold register_count(config) registers.
bool encode_output(const CellOutput& out, const RegisterMapConfig& config, std::span<std::uint16_t> map) noexcept;
/// Reads what encode_output wrote (pose count from the convention).
CellOutput decode_output(std::span<const std::uint16_t> map, const RegisterMapConfig& config) noexcept;
CellCommands decode_commands(std::span<const std::uint16_t> map) noexcept;

}  // namespace edgepose::codec
