// SPDX-License-Identifier: Apache-2.0
/// The MAVLink messages edgepose speaks (common.xml): HEARTBEAT, ODOMETRY, VISION_POSITION_ESTIMATE,
/// as plain structs with their payload layout.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <variant>

namespace edgepose::codec::mavlink {

inline constexpr std::size_t kMaxPayloadBytes = 255;

/// What a receiver needs to check and decode a message id (mavlink.io "Packet Serialization"):
/// the CRC_EXTRA seed and the payload length without (min) and with (max) extension fields.
struct MessageInfo {
  std::uint32_t id = 0;
  const char* name = "";
  std::uint8_t crc_extra = 0;
  std::uint8_t min_length = 0;
  std::uint8_t max_length = 0;
};

/// The known message ids, or nullptr (the parser counts those as unknown).
const MessageInfo* find_message(std::uint32_t id) noexcept;

// Enum values used here (common.xml / minimal.xml).
inline constexpr std::uint8_t kMavTypeOnboardController = 18;    ///< MAV_TYPE_ONBOARD_CONTROLLER
inline constexpr std::uint8_t kMavAutopilotInvalid = 8;          ///< MAV_AUTOPILOT_INVALID: not a flight controller
inline constexpr std::uint8_t kMavStateStandby = 3;              ///< MAV_STATE_STANDBY
inline constexpr std::uint8_t kMavStateActive = 4;               ///< MAV_STATE_ACTIVE
inline constexpr std::uint8_t kMavStateCritical = 5;             ///< MAV_STATE_CRITICAL
inline constexpr std::uint8_t kMavFrameBodyFrd = 12;             ///< MAV_FRAME_BODY_FRD
inline constexpr std::uint8_t kMavFrameLocalFrd = 20;            ///< MAV_FRAME_LOCAL_FRD
inline constexpr std::uint8_t kMavEstimatorTypeVision = 2;       ///< MAV_ESTIMATOR_TYPE_VISION
inline constexpr std::uint8_t kMavEstimatorTypeVio = 3;          ///< MAV_ESTIMATOR_TYPE_VIO
inline constexpr std::uint8_t kMavEstimatorTypeLidar = 7;        ///< MAV_ESTIMATOR_TYPE_LIDAR
inline constexpr std::uint8_t kMavCompIdVisualInertialOdometry = 197;  ///< MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY

/// HEARTBEAT (#0). Wire order: custom_mode, type, autopilot, base_mode, system_status, mavlink_version.
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  std::uint32_t custom_mode = 0;
  std::uint8_t type = kMavTypeOnboardController;
  std::uint8_t autopilot = kMavAutopilotInvalid;
  std::uint8_t base_mode = 0;
  std::uint8_t system_status = kMavStateStandby;
  std::uint8_t mavlink_version = 3;  ///< the uint8_t_mavlink_version field: 3 for MAVLink 2 dialects
};

/// VISION_POSITION_ESTIMATE (#102): position (m) and ZYX Euler angles (rad) in a local frame.
/// Extensions: covariance, reset_counter.
struct VisionPositionEstimate {
  static constexpr std::uint32_t kId = 102;
  std::uint64_t usec = 0;  ///< timestamp (us, boot or UNIX time)
  float x = 0, y = 0, z = 0;
  float roll = 0, pitch = 0, yaw = 0;
  std::array<float, 21> covariance{};  ///< upper triangle, row-major, of [x y z roll pitch yaw]; NaN first = unknown
  std::uint8_t reset_counter = 0;
};

/// ODOMETRY (#331). Extensions: reset_counter, estimator_type, quality.
struct Odometry {
  static constexpr std::uint32_t kId = 331;
  std::uint64_t time_usec = 0;
  std::uint8_t frame_id = kMavFrameLocalFrd;        ///< MAV_FRAME of the pose
  std::uint8_t child_frame_id = kMavFrameBodyFrd;   ///< MAV_FRAME of the velocities
  float x = 0, y = 0, z = 0;                        ///< m
  std::array<float, 4> q{1, 0, 0, 0};               ///< w, x, y, z
  float vx = 0, vy = 0, vz = 0;                     ///< m/s
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  ///< rad/s
  std::array<float, 21> pose_covariance{};
  std::array<float, 21> velocity_covariance{};
  std::uint8_t reset_counter = 0;
  std::uint8_t estimator_type = 0;  ///< MAV_ESTIMATOR_TYPE
  std::int8_t quality = 0;          ///< 0..100 %, 0 = unknown, -1 = failed
};

/// A payload at full length (extensions included): `length` of the 255 bytes are used.
struct Payload {
  std::array<std::uint8_t, kMaxPayloadBytes> bytes{};
  std::uint8_t length = 0;
  std::span<const std::uint8_t> view() const noexcept { return {bytes.data(), length}; }
};

/// Serializes a message at its full length (MessageInfo::max_length), little-endian, fields in
/// wire order. The frame encoder truncates trailing zeros.
Payload pack(const Heartbeat& m) noexcept;
Payload pack(const VisionPositionEstimate& m) noexcept;
Payload pack(const Odometry& m) noexcept;

/// Decodes a received payload. A shorter payload (v2 truncation, or a sender without the
/// extensions) reads as zero-extended; bytes beyond the known fields are ignored.
Heartbeat unpack_heartbeat(std::span<const std::uint8_t> payload) noexcept;
VisionPositionEstimate unpack_vision_position_estimate(std::span<const std::uint8_t> payload) noexcept;
Odometry unpack_odometry(std::span<const std::uint8_t> payload) noexcept;

using Message = std::variant<Heartbeat, VisionPositionEstimate, Odometry>;

/// Decodes a payload of a known id; nullopt for any other id.
std::optional<Message> unpack(std::uint32_t id, std::span<const std::uint8_t> payload) noexcept;

}  // namespace edgepose::codec::mavlink
