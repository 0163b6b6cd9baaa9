// SPDX-License-Identifier: Apache-2.0
/// CAN pose codec: a PoseMsg as four classic 8-byte frames plus a CANopen-style heartbeat, and back.
///
/// The frames are described, signal by signal, in docs/edgepose.dbc and explained in docs/can.md.
/// Ids follow the CANopen pre-defined connection set for node id N (1..127): 0x180+N, 0x280+N,
/// 0x380+N, 0x480+N (the four TPDO slots) and 0x700+N (NMT heartbeat). Every multi-byte field is
/// little-endian (Intel, DBC "@1"), as in CANopen. Byte 7 of each pose frame is the sequence
/// counter (PoseMsg::sequence mod 256): a consumer keeps a set only when all four agree.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "edgepose/core/pose.hpp"
#include "edgepose/core/rotation.hpp"
#include "edgepose/hal/can_bus.hpp"

namespace edgepose::codec {

/// Resolutions and limits of the pose frames (docs/can.md "Frames").
inline constexpr double kCanPositionStepM = 0.0001;      ///< int24, 0.1 mm: +-838.8607 m
inline constexpr double kCanAngleStepDeg = 0.01;         ///< int16, 0.01 deg: +-327.67 deg
inline constexpr double kCanQuaternionStep = 0.000125;   ///< int14, 1/8000: +-1.023875
inline constexpr double kCanQualityStep = 0.005;         ///< uint8, 0..200 = 0..1
inline constexpr std::int32_t kCanPositionMax = 0x7FFFFF;
inline constexpr std::int32_t kCanLatencyMaxMs = 254;    ///< 255 means "254 ms or more"

/// Bits of the status frame's `flags` byte: set when a value did not fit and was clamped, or
/// was not a number. A pose with a position flag is also sent with status `fault`.
enum CanPoseFlag : std::uint8_t {
  kCanFlagPositionSaturated = 1U << 0,  ///< |x|, |y| or |z| beyond 838.8607 m: sent clamped
  kCanFlagRotationSaturated = 1U << 1,  ///< an angle beyond +-327.67 deg: sent clamped
  kCanFlagLatencySaturated = 1U << 2,   ///< latency >= 255 ms (or negative): sent as 255 / 0
  kCanFlagNotFinite = 1U << 3,          ///< a position or rotation value was NaN/inf: sent as 0
  kCanFlagQualityClamped = 1U << 4,     ///< quality outside [0, 1] or NaN: sent clamped (NaN: 0)
};

/// Which frame of the set a CAN id is.
enum class CanPoseFrame : std::uint8_t { position_xy = 0, position_z_status = 1, angles = 2, quaternion = 3 };
inline constexpr std::size_t kCanPoseFrameCount = 4;

/// CANopen NMT states a heartbeat carries (CiA 301, 7.2.8.3.2.3).
enum class CanNmtState : std::uint8_t { boot_up = 0x00, stopped = 0x04, operational = 0x05, pre_operational = 0x7F };

struct CanPoseLayout {
  std::uint8_t node_id = 1;  ///< 1..127 (CANopen node id); frame ids are 0x180/0x280/0x380/0x480/0x700 + node_id
  /// Convention of the three angles in the `angles` frame (any but quaternion_wxyz; the
  /// quaternion frame is always sent as well). Default: Z-Y'-X'' (KUKA A/B/C, Epson U/V/W).
  core::RotationConvention angles = core::RotationConvention::intrinsic_zyx;
};

/// True when node_id is in 1..127 and `angles` is a three-value convention.
bool is_valid(const CanPoseLayout& layout) noexcept;

/// CAN id of one frame of the set, and of the heartbeat.
std::uint32_t can_id(const CanPoseLayout& layout, CanPoseFrame frame) noexcept;
std::uint32_t heartbeat_id(const CanPoseLayout& layout) noexcept;

using CanPoseFrames = std::array<hal::CanFrame, kCanPoseFrameCount>;

/// Encodes one pose into its four frames, in send order (position_xy first). Never fails:
/// values that do not fit are clamped and flagged (CanPoseFlag). `layout` must be valid.
CanPoseFrames encode_pose(const core::PoseMsg& pose, const CanPoseLayout& layout) noexcept;

/// The heartbeat frame: byte 0 NMT state (what a CANopen consumer reads), byte 1 a counter that
/// increments per heartbeat (edgepose extension, dlc 2).
hal::CanFrame encode_heartbeat(const CanPoseLayout& layout, CanNmtState state, std::uint8_t counter) noexcept;

/// One pose as it came off the bus, in physical units.
struct CanPoseReading {
  std::uint8_t sequence = 0;
  std::array<double, 3> position_m{};
  std::array<double, 3> angles_rad{};          ///< in `angles_convention`
  core::RotationConvention angles_convention = core::RotationConvention::intrinsic_zyx;
  std::array<double, 4> quaternion_wxyz{};
  core::PoseStatus status = core::PoseStatus::lost;
  std::uint8_t degenerate_axes = 0;
  double quality = 0;
  std::uint8_t flags = 0;      ///< CanPoseFlag bits
  std::int32_t latency_ms = 0; ///< 255 when saturated
};

/// Collects frames of one node into complete pose sets. Pure: no I/O, no allocation.
class CanPoseDecoder {
 public:
  explicit CanPoseDecoder(const CanPoseLayout& layout) noexcept : layout_(layout) {}

  enum class Outcome : std::uint8_t {
    ignored,     ///< not one of this node's pose frames (other id, extended, RTR)
    partial,     ///< stored; the set is not complete yet
    complete,    ///< the set is complete: reading() holds it
    torn,        ///< a frame's sequence differs from the set being collected: the old set is
                 ///< dropped (counted) and this frame starts a new one
    malformed,   ///< wrong dlc or a value outside its table (counted, dropped)
  };
  Outcome feed(const hal::CanFrame& frame) noexcept;

  /// The last complete set.
  const CanPoseReading& reading() const noexcept { return reading_; }
  /// The pose of the last complete set, built from the quaternion frame.
  core::PoseMsg pose() const noexcept;
  std::uint64_t torn_sets() const noexcept { return torn_; }
  std::uint64_t malformed_frames() const noexcept { return malformed_; }

 private:
  CanPoseLayout layout_;
  CanPoseReading building_;
  CanPoseReading reading_;
  std::uint8_t have_ = 0;  ///< bit i: frame i of the set being built has arrived
  std::uint64_t torn_ = 0;
  std::uint64_t malformed_ = 0;
};

/// Decodes a heartbeat of this node: (state, counter); nullopt for other frames.
struct CanHeartbeat {
  CanNmtState state = CanNmtState::boot_up;
  std::uint8_t counter = 0;
};
std::optional<CanHeartbeat> decode_heartbeat(const hal::CanFrame& frame, const CanPoseLayout& layout) noexcept;

}  // namespace edgepose::codec
