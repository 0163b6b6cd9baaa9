// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/can_pose_codec.hpp"

#include <cmath>
#include <numbers>

#include "edgepose/core/time.hpp"

namespace edgepose::codec {

namespace {

using core::RotationConvention;

constexpr std::uint32_t kPdoBase[kCanPoseFrameCount] = {0x180, 0x280, 0x380, 0x480};
constexpr std::uint32_t kHeartbeatBase = 0x700;
constexpr std::size_t kSequenceByte = 7;
constexpr std::int32_t kInt16Max = 0x7FFF;
constexpr std::int32_t kInt14Max = 0x1FFF;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// value / step rounded to an integer in [-max, max]; clamps and flags what does not fit.
std::int32_t quantise(double value, double step, std::int32_t max, std::uint8_t saturated_flag, std::uint8_t& flags) noexcept {
  if (!std::isfinite(value)) {
    flags |= kCanFlagNotFinite;
    return 0;
  }
  const double q = std::round(value / step);
  if (q > max) {
    flags |= saturated_flag;
    return max;
  }
  if (q < -max) {
    flags |= saturated_flag;
    return -max;
  }
  return static_cast<std::int32_t>(q);
}

/// Little-endian (Intel) bit field write/read: `bits` bits starting at bit `start` (DBC @1).
void put_bits(std::array<std::uint8_t, 8>& data, unsigned start, unsigned bits, std::uint32_t value) noexcept {
  for (unsigned i = 0; i < bits; ++i) {
    const unsigned b = start + i;
    const std::uint8_t mask = static_cast<std::uint8_t>(1U << (b % 8));
    if ((value >> i) & 1U) {
      data[b / 8] |= mask;
    } else {
      data[b / 8] &= static_cast<std::uint8_t>(~mask);
    }
  }
}
std::uint32_t get_bits(const std::array<std::uint8_t, 8>& data, unsigned start, unsigned bits) noexcept {
  std::uint32_t v = 0;
  for (unsigned i = 0; i < bits; ++i) {
    const unsigned b = start + i;
    v |= static_cast<std::uint32_t>((data[b / 8] >> (b % 8)) & 1U) << i;
  }
  return v;
}
std::int32_t get_signed(const std::array<std::uint8_t, 8>& data, unsigned start, unsigned bits) noexcept {
  const std::uint32_t raw = get_bits(data, start, bits);
  const std::uint32_t sign = 1U << (bits - 1);
  return static_cast<std::int32_t>(raw ^ sign) - static_cast<std::int32_t>(sign);  // two's complement
}
void put_signed(std::array<std::uint8_t, 8>& data, unsigned start, unsigned bits, std::int32_t value) noexcept {
  put_bits(data, start, bits, static_cast<std::uint32_t>(value) & ((1U << bits) - 1U));
}

hal::CanFrame frame_with_id(std::uint32_t id, std::uint8_t dlc) noexcept {
  hal::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

}  // namespace

bool is_valid(const CanPoseLayout& layout) noexcept {
  return layout.node_id >= 1 && layout.node_id <= 127 && core::value_count(layout.angles) == 3;
}

std::uint32_t can_id(const CanPoseLayout& layout, CanPoseFrame frame) noexcept {
  return kPdoBase[static_cast<std::size_t>(frame)] + layout.node_id;
}
std::uint32_t heartbeat_id(const CanPoseLayout& layout) noexcept { return kHeartbeatBase + layout.node_id; }

CanPoseFrames encode_pose(const core::PoseMsg& pose, const CanPoseLayout& layout) noexcept {
  CanPoseFrames frames;
  for (std::size_t i = 0; i < kCanPoseFrameCount; ++i) {
    frames[i] = frame_with_id(can_id(layout, static_cast<CanPoseFrame>(i)), 8);
    frames[i].data[kSequenceByte] = static_cast<std::uint8_t>(pose.sequence & 0xFFU);
  }
  std::uint8_t flags = 0;

  // Position: int24 in 0.1 mm units.
  std::array<std::int32_t, 3> p{};
  for (int i = 0; i < 3; ++i) {
    p[static_cast<std::size_t>(i)] = quantise(pose.T_parent_child.translation()(i), kCanPositionStepM, kCanPositionMax,
                                              kCanFlagPositionSaturated, flags);
  }
  // Rotation: three angles in 0.01 deg (int16) and the unit quaternion in 1/8000 (int14).
  const Eigen::Matrix3d R = pose.T_parent_child.linear();
  const bool rotation_finite = R.allFinite();
  const core::RotationValues angles = rotation_finite ? core::to_convention(R, layout.angles) : core::RotationValues{};
  const core::RotationValues quat = rotation_finite ? core::to_convention(R, RotationConvention::quaternion_wxyz) : core::RotationValues{};
  if (!rotation_finite) flags |= kCanFlagNotFinite;
  std::array<std::int32_t, 3> a{};
  for (std::size_t i = 0; i < 3; ++i) {
    a[i] = quantise(angles[i] * kRadToDeg, kCanAngleStepDeg, kInt16Max, kCanFlagRotationSaturated, flags);
  }
  std::array<std::int32_t, 4> q{};
  for (std::size_t i = 0; i < 4; ++i) q[i] = quantise(quat[i], kCanQuaternionStep, kInt14Max, kCanFlagRotationSaturated, flags);

  // Latency: whole ms, 0..254; 255 means "254 ms or more".
  std::int64_t latency_ms = (pose.latency_ns + core::kNsPerMs / 2) / core::kNsPerMs;
  if (pose.latency_ns < 0) {
    latency_ms = 0;
    flags |= kCanFlagLatencySaturated;
  } else if (latency_ms > kCanLatencyMaxMs) {
    latency_ms = 255;
    flags |= kCanFlagLatencySaturated;
  }
  // Quality: 0..1 in steps of 0.005 (0..200).
  double quality = pose.quality;
  if (!(quality >= 0.0 && quality <= 1.0)) {
    flags |= kCanFlagQualityClamped;
    quality = quality > 1.0 ? 1.0 : 0.0;  // NaN and negatives: 0
  }
  // Values that were clamped or not numbers never travel as a usable pose.
  core::PoseStatus status = pose.status;
  if ((flags & (kCanFlagPositionSaturated | kCanFlagRotationSaturated | kCanFlagNotFinite)) != 0) {
    status = core::PoseStatus::fault;
  }

  auto& xy = frames[static_cast<std::size_t>(CanPoseFrame::position_xy)].data;
  put_signed(xy, 0, 24, p[0]);
  put_signed(xy, 24, 24, p[1]);
  xy[6] = static_cast<std::uint8_t>(latency_ms);

  auto& zs = frames[static_cast<std::size_t>(CanPoseFrame::position_z_status)].data;
  put_signed(zs, 0, 24, p[2]);
  zs[3] = static_cast<std::uint8_t>(status);
  zs[4] = static_cast<std::uint8_t>(pose.degenerate_axes & 0x3FU);
  zs[5] = static_cast<std::uint8_t>(std::lround(quality / kCanQualityStep));
  zs[6] = flags;

  auto& an = frames[static_cast<std::size_t>(CanPoseFrame::angles)].data;
  for (unsigned i = 0; i < 3; ++i) put_signed(an, 16 * i, 16, a[i]);
  an[6] = static_cast<std::uint8_t>(layout.angles);

  auto& qu = frames[static_cast<std::size_t>(CanPoseFrame::quaternion)].data;
  for (unsigned i = 0; i < 4; ++i) put_signed(qu, 14 * i, 14, q[i]);
  return frames;
}

hal::CanFrame encode_heartbeat(const CanPoseLayout& layout, CanNmtState state, std::uint8_t counter) noexcept {
  hal::CanFrame f = frame_with_id(heartbeat_id(layout), 2);
  f.data[0] = static_cast<std::uint8_t>(state);
  f.data[1] = counter;
  return f;
}

CanPoseDecoder::Outcome CanPoseDecoder::feed(const hal::CanFrame& frame) noexcept {
  if (frame.extended || frame.remote) return Outcome::ignored;
  std::size_t index = kCanPoseFrameCount;
  for (std::size_t i = 0; i < kCanPoseFrameCount; ++i) {
    if (frame.id == can_id(layout_, static_cast<CanPoseFrame>(i))) index = i;
  }
  if (index == kCanPoseFrameCount) return Outcome::ignored;
  const auto& d = frame.data;
  if (frame.dlc != 8) {
    ++malformed_;
    return Outcome::malformed;
  }
  if (index == static_cast<std::size_t>(CanPoseFrame::position_z_status) && d[3] > static_cast<std::uint8_t>(core::PoseStatus::fault)) {
    ++malformed_;
    return Outcome::malformed;
  }
  if (index == static_cast<std::size_t>(CanPoseFrame::angles) &&
      (d[6] > static_cast<std::uint8_t>(RotationConvention::intrinsic_zyz) ||
       d[6] == static_cast<std::uint8_t>(RotationConvention::quaternion_wxyz))) {
    ++malformed_;
    return Outcome::malformed;
  }
  Outcome outcome = Outcome::partial;
  const std::uint8_t seq = d[kSequenceByte];
  if (have_ != 0 && seq != building_.sequence) {
    ++torn_;
    have_ = 0;
    outcome = Outcome::torn;
  }
  building_.sequence = seq;
  switch (static_cast<CanPoseFrame>(index)) {
    case CanPoseFrame::position_xy:
      building_.position_m[0] = get_signed(d, 0, 24) * kCanPositionStepM;
      building_.position_m[1] = get_signed(d, 24, 24) * kCanPositionStepM;
      building_.latency_ms = d[6];
      break;
    case CanPoseFrame::position_z_status:
      building_.position_m[2] = get_signed(d, 0, 24) * kCanPositionStepM;
      building_.status = static_cast<core::PoseStatus>(d[3]);
      building_.degenerate_axes = d[4];
      building_.quality = d[5] * kCanQualityStep;
      building_.flags = d[6];
      break;
    case CanPoseFrame::angles:
      for (unsigned i = 0; i < 3; ++i) building_.angles_rad[i] = get_signed(d, 16 * i, 16) * kCanAngleStepDeg / kRadToDeg;
      building_.angles_convention = static_cast<RotationConvention>(d[6]);
      break;
    case CanPoseFrame::quaternion:
      for (unsigned i = 0; i < 4; ++i) building_.quaternion_wxyz[i] = get_signed(d, 14 * i, 14) * kCanQuaternionStep;
      break;
  }
  have_ |= static_cast<std::uint8_t>(1U << index);
  if (have_ == (1U << kCanPoseFrameCount) - 1U) {
    reading_ = building_;
    have_ = 0;
    return Outcome::complete;
  }
  return outcome;
}

core::PoseMsg CanPoseDecoder::pose() const noexcept {
  core::PoseMsg p;
  p.sequence = reading_.sequence;
  p.T_parent_child.translation() = Eigen::Vector3d(reading_.position_m[0], reading_.position_m[1], reading_.position_m[2]);
  const auto& q = reading_.quaternion_wxyz;
  p.T_parent_child.linear() = core::from_convention({q[0], q[1], q[2], q[3]}, RotationConvention::quaternion_wxyz);
  p.status = reading_.status;
  p.degenerate_axes = reading_.degenerate_axes;
  p.quality = static_cast<float>(reading_.quality);
  p.latency_ns = static_cast<std::int64_t>(reading_.latency_ms) * core::kNsPerMs;
  return p;
}

std::optional<CanHeartbeat> decode_heartbeat(const hal::CanFrame& frame, const CanPoseLayout& layout) noexcept {
  if (frame.extended || frame.remote || frame.id != heartbeat_id(layout) || frame.dlc < 1) return std::nullopt;
  CanHeartbeat hb;
  hb.state = static_cast<CanNmtState>(frame.data[0]);
  hb.counter = frame.dlc >= 2 ? frame.data[1] : 0;
  return hb;
}

}  // namespace edgepose::codec
