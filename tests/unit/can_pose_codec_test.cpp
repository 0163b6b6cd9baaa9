// SPDX-License-Identifier: Apache-2.0
// CAN pose codec: golden frames worked out by hand from the layout in docs/can.md, the decoder
// (complete, torn, malformed sets), and the saturation rules.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "edgepose/codec/can_pose_codec.hpp"

namespace edgepose::codec {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

core::PoseMsg rotated_pose(const Eigen::Vector3d& t, double angle_rad, const Eigen::Vector3d& axis) {
  core::PoseMsg p;
  p.T_parent_child = Eigen::Isometry3d::Identity();
  p.T_parent_child.translate(t);
  p.T_parent_child.rotate(Eigen::AngleAxisd(angle_rad, axis.normalized()));
  return p;
}

// Golden vector 1, by hand:
//   x = 0.1234 m = 1234 (0.1 mm) = 0x0004D2 -> D2 04 00
//   y = -0.5 m = -5000 -> 2^24 - 5000 = 0xFFEC78 -> 78 EC FF
//   latency 12.4 ms -> 12 = 0x0C; sequence 300 mod 256 = 44 = 0x2C
//   z = 1.0 m = 10000 = 0x002710 -> 10 27 00; status degenerate = 2; axes bit 2 (tz) = 0x04;
//   quality 0.75 / 0.005 = 150 = 0x96; flags 0
//   90 deg about Z: intrinsic Z-Y'-X'' (u, v, w) = (90, 0, 0) deg -> u = 9000 = 0x2328 -> 28 23;
//   convention intrinsic_zyx = 3
//   quaternion (cos 45, 0, 0, sin 45): 0.70710678 / 0.000125 = 5656.85 -> 5657 = 0x1619;
//   w at bits 0..13: byte0 0x19, byte1 0x16; z at bits 42..55: (5657 << 2) & 0xFF = 0x64 in
//   byte 5, 5657 >> 6 = 0x58 in byte 6.
TEST(CanPoseCodec, GoldenFramesForADegeneratePoseTurnedAboutZ) {
  core::PoseMsg p = rotated_pose({0.1234, -0.5, 1.0}, std::numbers::pi / 2, Eigen::Vector3d::UnitZ());
  p.sequence = 300;
  p.latency_ns = 12'400'000;
  p.status = core::PoseStatus::degenerate;
  p.degenerate_axes = 0x04;
  p.quality = 0.75F;
  const CanPoseLayout layout{1, core::RotationConvention::intrinsic_zyx};
  const CanPoseFrames f = encode_pose(p, layout);

  EXPECT_EQ(f[0].id, 0x181U);
  EXPECT_EQ(f[1].id, 0x281U);
  EXPECT_EQ(f[2].id, 0x381U);
  EXPECT_EQ(f[3].id, 0x481U);
  for (const auto& frame : f) {
    EXPECT_EQ(frame.dlc, 8);
    EXPECT_FALSE(frame.extended);
  }
  EXPECT_EQ(f[0].data, (Bytes{0xD2, 0x04, 0x00, 0x78, 0xEC, 0xFF, 0x0C, 0x2C}));
  EXPECT_EQ(f[1].data, (Bytes{0x10, 0x27, 0x00, 0x02, 0x04, 0x96, 0x00, 0x2C}));
  EXPECT_EQ(f[2].data, (Bytes{0x28, 0x23, 0x00, 0x00, 0x00, 0x00, 0x03, 0x2C}));
  EXPECT_EQ(f[3].data, (Bytes{0x19, 0x16, 0x00, 0x00, 0x00, 0x64, 0x58, 0x2C}));
}

// Golden vector 2, by hand (clamping):
//   x = 1000 m > 838.8607 m -> 0x7FFFFF -> FF FF 7F, flag bit0; y = -1000 m -> -0x7FFFFF =
//   0x800001 -> 01 00 80; latency 300 ms -> 255, flag bit2; quality 1.5 -> 1.0 = 200 = 0xC8,
//   flag bit4; flags = 0x15; the clamped position forces status fault (4) although ok was given.
//   -90 deg about X: (u, v, w) = (0, 0, -90) deg -> w = -9000 = 0xDCD8 -> D8 DC; convention 3.
//   quaternion (cos 45, -sin 45, 0, 0): w = 5657 -> byte0 0x19, byte1 low 6 bits 0x16;
//   x = -5657 -> 2^14 - 5657 = 10727 = 0x29E7 at bits 14..27: byte1 bits 6-7 = 10727 & 3 = 3
//   (byte1 = 0x16 | 0xC0 = 0xD6), byte2 = (10727 >> 2) & 0xFF = 0x79, byte3 = 10727 >> 10 = 0x0A.
//   Node id 0x10: ids 0x190, 0x290, 0x390, 0x490. Sequence 7.
TEST(CanPoseCodec, GoldenFramesForAClampedPoseTurnedAboutX) {
  core::PoseMsg p = rotated_pose({1000.0, -1000.0, 0.0}, -std::numbers::pi / 2, Eigen::Vector3d::UnitX());
  p.sequence = 7;
  p.latency_ns = 300'000'000;
  p.status = core::PoseStatus::ok;
  p.quality = 1.5F;
  const CanPoseFrames f = encode_pose(p, {0x10, core::RotationConvention::intrinsic_zyx});
  EXPECT_EQ(f[0].id, 0x190U);
  EXPECT_EQ(f[3].id, 0x490U);
  EXPECT_EQ(f[0].data, (Bytes{0xFF, 0xFF, 0x7F, 0x01, 0x00, 0x80, 0xFF, 0x07}));
  EXPECT_EQ(f[1].data, (Bytes{0x00, 0x00, 0x00, 0x04, 0x00, 0xC8, 0x15, 0x07}));
  EXPECT_EQ(f[2].data, (Bytes{0x00, 0x00, 0x00, 0x00, 0xD8, 0xDC, 0x03, 0x07}));
  EXPECT_EQ(f[3].data, (Bytes{0x19, 0xD6, 0x79, 0x0A, 0x00, 0x00, 0x00, 0x07}));
}

// Golden vector 3: heartbeat of node 5, operational (CiA 301: 0x05), counter 9 -> id 0x705, 05 09.
TEST(CanPoseCodec, GoldenHeartbeat) {
  const hal::CanFrame hb = encode_heartbeat({5, core::RotationConvention::intrinsic_zyx}, CanNmtState::operational, 9);
  EXPECT_EQ(hb.id, 0x705U);
  EXPECT_EQ(hb.dlc, 2);
  EXPECT_EQ(hb.data[0], 0x05);
  EXPECT_EQ(hb.data[1], 9);
  const auto back = decode_heartbeat(hb, {5, core::RotationConvention::intrinsic_zyx});
  ASSERT_TRUE(back);
  EXPECT_EQ(back->state, CanNmtState::operational);
  EXPECT_EQ(back->counter, 9);
  EXPECT_FALSE(decode_heartbeat(hb, {6, core::RotationConvention::intrinsic_zyx}));
}

TEST(CanPoseCodec, NonFinitePositionIsSentAsZeroAndFault) {
  core::PoseMsg p;
  p.status = core::PoseStatus::ok;
  p.T_parent_child.translation() = Eigen::Vector3d(std::nan(""), 0.5, 0.0);
  const CanPoseFrames f = encode_pose(p, {});
  EXPECT_EQ(f[0].data[0], 0);
  EXPECT_EQ(f[0].data[1], 0);
  EXPECT_EQ(f[0].data[2], 0);
  EXPECT_EQ(f[1].data[3], static_cast<std::uint8_t>(core::PoseStatus::fault));
  EXPECT_EQ(f[1].data[6] & kCanFlagNotFinite, kCanFlagNotFinite);
}

TEST(CanPoseCodec, LayoutValidation) {
  EXPECT_TRUE(is_valid({1, core::RotationConvention::fixed_xyz}));
  EXPECT_TRUE(is_valid({127, core::RotationConvention::rotation_vector}));
  EXPECT_FALSE(is_valid({0, core::RotationConvention::intrinsic_zyx}));
  EXPECT_FALSE(is_valid({128, core::RotationConvention::intrinsic_zyx}));
  EXPECT_FALSE(is_valid({1, core::RotationConvention::quaternion_wxyz}));
}

TEST(CanPoseDecoder, RoundTripsWithinOneStep) {
  const CanPoseLayout layout{3, core::RotationConvention::fixed_xyz};
  CanPoseDecoder decoder(layout);
  for (int i = 0; i < 40; ++i) {
    core::PoseMsg p = rotated_pose({0.37 * i - 5.0, 2.5 - 0.11 * i, 0.013 * i}, 0.15 * i - 3.0,
                                   Eigen::Vector3d(1.0, 0.3 * i - 4.0, 0.7));
    p.sequence = static_cast<std::uint64_t>(i) * 37;
    p.status = static_cast<core::PoseStatus>(i % 5);
    p.degenerate_axes = static_cast<std::uint8_t>(i % 64);
    p.quality = static_cast<float>(i) / 40.0F;
    p.latency_ns = i * 3'000'000;
    const CanPoseFrames frames = encode_pose(p, layout);
    for (std::size_t k = 0; k + 1 < frames.size(); ++k) EXPECT_EQ(decoder.feed(frames[k]), CanPoseDecoder::Outcome::partial);
    ASSERT_EQ(decoder.feed(frames.back()), CanPoseDecoder::Outcome::complete);
    const CanPoseReading& r = decoder.reading();
    EXPECT_EQ(r.sequence, static_cast<std::uint8_t>(p.sequence % 256));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.position_m[static_cast<std::size_t>(k)], p.T_parent_child.translation()(k), 0.5 * kCanPositionStepM + 1e-12);
    EXPECT_EQ(r.status, p.status);
    EXPECT_EQ(r.degenerate_axes, p.degenerate_axes);
    EXPECT_NEAR(r.quality, p.quality, 0.0025 + 1e-6);
    EXPECT_EQ(r.latency_ms, i * 3);
    EXPECT_EQ(r.angles_convention, core::RotationConvention::fixed_xyz);
    // Rotation from the quaternion frame within int14 rounding: angle error below ~2e-4 rad.
    const core::PoseMsg back = decoder.pose();
    const Eigen::AngleAxisd err(back.T_parent_child.linear().transpose() * p.T_parent_child.linear());
    EXPECT_LT(std::abs(err.angle()), 5e-4) << "pose " << i;
    // And from the three angles (0.01 deg steps).
    const Eigen::Matrix3d R_angles = core::from_convention({r.angles_rad[0], r.angles_rad[1], r.angles_rad[2], 0}, r.angles_convention);
    const Eigen::AngleAxisd err_angles(R_angles.transpose() * p.T_parent_child.linear());
    EXPECT_LT(std::abs(err_angles.angle()), 3 * 0.005 * std::numbers::pi / 180 + 1e-9) << "pose " << i;
  }
  EXPECT_EQ(decoder.torn_sets(), 0U);
}

TEST(CanPoseDecoder, ATornSetIsCountedAndNeverCompletes) {
  const CanPoseLayout layout{};
  CanPoseDecoder decoder(layout);
  core::PoseMsg a;
  a.sequence = 1;
  core::PoseMsg b = a;
  b.sequence = 2;
  const CanPoseFrames fa = encode_pose(a, layout);
  const CanPoseFrames fb = encode_pose(b, layout);
  EXPECT_EQ(decoder.feed(fa[0]), CanPoseDecoder::Outcome::partial);
  EXPECT_EQ(decoder.feed(fa[1]), CanPoseDecoder::Outcome::partial);
  EXPECT_EQ(decoder.feed(fb[2]), CanPoseDecoder::Outcome::torn);  // set 1 lost its last two frames
  EXPECT_EQ(decoder.feed(fb[3]), CanPoseDecoder::Outcome::partial);
  EXPECT_EQ(decoder.feed(fb[0]), CanPoseDecoder::Outcome::partial);
  EXPECT_EQ(decoder.feed(fb[1]), CanPoseDecoder::Outcome::complete);
  EXPECT_EQ(decoder.reading().sequence, 2);
  EXPECT_EQ(decoder.torn_sets(), 1U);
}

TEST(CanPoseDecoder, OtherFramesAreIgnoredAndBadOnesCounted) {
  const CanPoseLayout layout{};
  CanPoseDecoder decoder(layout);
  hal::CanFrame other{0x182, false, false, 8, {}, 0};
  EXPECT_EQ(decoder.feed(other), CanPoseDecoder::Outcome::ignored);
  hal::CanFrame extended{0x181, true, false, 8, {}, 0};
  EXPECT_EQ(decoder.feed(extended), CanPoseDecoder::Outcome::ignored);
  CanPoseFrames f = encode_pose(core::PoseMsg{}, layout);
  f[0].dlc = 6;
  EXPECT_EQ(decoder.feed(f[0]), CanPoseDecoder::Outcome::malformed);
  f[1].data[3] = 9;  // no such status
  EXPECT_EQ(decoder.feed(f[1]), CanPoseDecoder::Outcome::malformed);
  f[2].data[6] = 0;  // quaternion is not an angle convention
  EXPECT_EQ(decoder.feed(f[2]), CanPoseDecoder::Outcome::malformed);
  EXPECT_EQ(decoder.malformed_frames(), 3U);
}

}  // namespace
}  // namespace edgepose::codec
