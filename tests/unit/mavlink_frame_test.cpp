// SPDX-License-Identifier: Apache-2.0
// MAVLink 2 frames: a published golden frame, payload layouts against the field offsets of the
// generated C headers, v2 truncation, round trips, and the parser on hostile byte streams.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "edgepose/codec/mavlink_crc.hpp"
#include "edgepose/codec/mavlink_frame.hpp"

namespace edgepose::codec::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

// HEARTBEAT_V2 from rust-mavlink's tests (mavlink/rust-mavlink, mavlink/tests/test_shared and
// v2_encode_decode_tests.rs): seq 239, sysid 1, compid 1, custom_mode 5, MAV_TYPE_QUADROTOR (2),
// MAV_AUTOPILOT_ARDUPILOTMEGA (3), base_mode 0x59, MAV_STATE_STANDBY (3), version 3.
const Bytes kRustHeartbeatV2{0xFD, 0x09, 0, 0, 0xEF, 0x01, 0x01, 0x00, 0x00, 0x00, 0x05, 0x00,
                             0x00, 0x00, 0x02, 0x03, 0x59, 0x03, 0x03, 16, 240};

Heartbeat rust_heartbeat() {
  Heartbeat h;
  h.custom_mode = 5;
  h.type = 2;
  h.autopilot = 3;
  h.base_mode = 0x59;
  h.system_status = 3;
  h.mavlink_version = 3;
  return h;
}

template <typename Msg>
Bytes encode(const Msg& m, FrameHeader header = {}) {
  Bytes out(kMaxFrameBytes);
  auto n = encode_message(header, m, out);
  EXPECT_TRUE(n) << n.error().message();
  out.resize(n ? *n : 0);
  return out;
}

std::vector<Frame> parse_all(Parser& parser, const Bytes& bytes) {
  std::vector<Frame> frames;
  parser.feed(bytes, [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

Odometry distinctive_odometry() {
  Odometry m;
  m.time_usec = 0x0102030405060708ULL;
  m.frame_id = kMavFrameLocalFrd;
  m.child_frame_id = kMavFrameBodyFrd;
  m.x = 1.5F;
  m.y = -2.25F;
  m.z = 3.0F;
  m.q = {0.5F, 0.5F, -0.5F, 0.5F};
  m.vx = 0.1F;
  m.vy = 0.2F;
  m.vz = 0.3F;
  m.rollspeed = 0.4F;
  m.pitchspeed = 0.5F;
  m.yawspeed = 0.6F;
  for (std::size_t i = 0; i < 21; ++i) {
    m.pose_covariance[i] = 0.01F * static_cast<float>(i + 1);
    m.velocity_covariance[i] = -0.02F * static_cast<float>(i + 1);
  }
  m.reset_counter = 7;
  m.estimator_type = kMavEstimatorTypeLidar;
  m.quality = 85;
  return m;
}

template <typename T>
void put_at(Bytes& b, std::size_t offset, T v) {  // little-endian host (x86, aarch64)
  std::memcpy(b.data() + offset, &v, sizeof v);
}

TEST(MavlinkFrame, EncodesThePublishedHeartbeatByteForByte) {
  FrameHeader h;
  h.seq = 239;
  h.sysid = 1;
  h.compid = 1;
  EXPECT_EQ(encode(rust_heartbeat(), h), kRustHeartbeatV2);
}

TEST(MavlinkFrame, ParsesThePublishedHeartbeat) {
  Parser parser;
  const auto frames = parse_all(parser, kRustHeartbeatV2);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].header.seq, 239);
  EXPECT_EQ(frames[0].header.sysid, 1);
  EXPECT_EQ(frames[0].header.msgid, Heartbeat::kId);
  const Heartbeat hb = unpack_heartbeat(frames[0].payload.view());
  EXPECT_EQ(hb.custom_mode, 5U);
  EXPECT_EQ(hb.type, 2);
  EXPECT_EQ(hb.autopilot, 3);
  EXPECT_EQ(hb.base_mode, 0x59);
  EXPECT_EQ(hb.system_status, 3);
  EXPECT_EQ(hb.mavlink_version, 3);
}

TEST(MavlinkPayload, OdometryLayoutMatchesTheGeneratedHeaderOffsets) {
  // Offsets from MAVLINK_MESSAGE_INFO_ODOMETRY in the C header mavgen makes from common.xml
  // (time_usec 0, x 8, ..., pose_covariance 60, velocity_covariance 144, frame_id 228, ...).
  const Odometry m = distinctive_odometry();
  Bytes expected(233, 0);
  put_at(expected, 0, m.time_usec);
  const float floats[] = {m.x, m.y, m.z, m.q[0], m.q[1], m.q[2], m.q[3], m.vx, m.vy, m.vz, m.rollspeed, m.pitchspeed, m.yawspeed};
  for (std::size_t i = 0; i < 13; ++i) put_at(expected, 8 + 4 * i, floats[i]);
  for (std::size_t i = 0; i < 21; ++i) put_at(expected, 60 + 4 * i, m.pose_covariance[i]);
  for (std::size_t i = 0; i < 21; ++i) put_at(expected, 144 + 4 * i, m.velocity_covariance[i]);
  expected[228] = m.frame_id;
  expected[229] = m.child_frame_id;
  expected[230] = m.reset_counter;
  expected[231] = m.estimator_type;
  expected[232] = static_cast<std::uint8_t>(m.quality);
  const Payload p = pack(m);
  EXPECT_EQ(Bytes(p.view().begin(), p.view().end()), expected);
}

TEST(MavlinkPayload, VisionPositionEstimateLayoutMatchesTheGeneratedHeaderOffsets) {
  // usec 0, x 8, y 12, z 16, roll 20, pitch 24, yaw 28, covariance 32 (extension), reset_counter 116.
  VisionPositionEstimate m;
  m.usec = 123456789;
  m.x = 1;
  m.y = 2;
  m.z = 3;
  m.roll = 0.1F;
  m.pitch = 0.2F;
  m.yaw = 0.3F;
  for (std::size_t i = 0; i < 21; ++i) m.covariance[i] = static_cast<float>(i) + 0.5F;
  m.reset_counter = 9;
  Bytes expected(117, 0);
  put_at(expected, 0, m.usec);
  const float floats[] = {m.x, m.y, m.z, m.roll, m.pitch, m.yaw};
  for (std::size_t i = 0; i < 6; ++i) put_at(expected, 8 + 4 * i, floats[i]);
  for (std::size_t i = 0; i < 21; ++i) put_at(expected, 32 + 4 * i, m.covariance[i]);
  expected[116] = 9;
  const Payload p = pack(m);
  EXPECT_EQ(Bytes(p.view().begin(), p.view().end()), expected);
}

TEST(MavlinkPayload, PackedLengthsAreTheTableMaxima) {
  EXPECT_EQ(pack(Heartbeat{}).length, find_message(Heartbeat::kId)->max_length);
  EXPECT_EQ(pack(VisionPositionEstimate{}).length, find_message(VisionPositionEstimate::kId)->max_length);
  EXPECT_EQ(pack(Odometry{}).length, find_message(Odometry::kId)->max_length);
}

TEST(MavlinkFrame, OdometryRoundTripsThroughFrameAndParser) {
  const Odometry m = distinctive_odometry();
  FrameHeader h;
  h.seq = 42;
  h.sysid = 3;
  h.compid = 197;
  const Bytes frame = encode(m, h);
  ASSERT_EQ(frame.size(), 10U + 233U + 2U);
  EXPECT_EQ(frame[7] | (frame[8] << 8) | (frame[9] << 16), 331) << "24-bit msgid, little-endian";
  Parser parser;
  const auto frames = parse_all(parser, frame);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].header.seq, 42);
  EXPECT_EQ(frames[0].header.sysid, 3);
  EXPECT_EQ(frames[0].header.compid, 197);
  auto decoded = unpack(frames[0].header.msgid, frames[0].payload.view());
  ASSERT_TRUE(decoded && std::holds_alternative<Odometry>(*decoded));
  const Odometry& d = std::get<Odometry>(*decoded);
  EXPECT_EQ(d.time_usec, m.time_usec);
  EXPECT_EQ(d.x, m.x);
  EXPECT_EQ(d.y, m.y);
  EXPECT_EQ(d.q, m.q);
  EXPECT_EQ(d.yawspeed, m.yawspeed);
  EXPECT_EQ(d.pose_covariance, m.pose_covariance);
  EXPECT_EQ(d.velocity_covariance, m.velocity_covariance);
  EXPECT_EQ(d.frame_id, m.frame_id);
  EXPECT_EQ(d.child_frame_id, m.child_frame_id);
  EXPECT_EQ(d.reset_counter, 7);
  EXPECT_EQ(d.estimator_type, kMavEstimatorTypeLidar);
  EXPECT_EQ(d.quality, 85);
}

TEST(MavlinkTruncation, TrailingZeroExtensionsAreCutAndReadBackAsZero) {
  Odometry m = distinctive_odometry();
  m.quality = 0;
  EXPECT_EQ(encode(m)[1], 232) << "quality 0 is cut";
  m.estimator_type = 0;
  m.reset_counter = 0;
  const Bytes frame = encode(m);
  EXPECT_EQ(frame[1], 230) << "all three extensions zero: the MAVLink 1-sized payload";
  Parser parser;
  const auto frames = parse_all(parser, frame);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].payload.length, 230);
  const Odometry d = unpack_odometry(frames[0].payload.view());
  EXPECT_EQ(d.child_frame_id, kMavFrameBodyFrd);
  EXPECT_EQ(d.quality, 0);
  EXPECT_EQ(d.reset_counter, 0);
}

TEST(MavlinkTruncation, AnAllZeroPayloadKeepsOneByte) {
  const Bytes frame = encode(VisionPositionEstimate{});
  EXPECT_EQ(frame[1], 1) << "mavlink.io: the first byte is never truncated";
  EXPECT_EQ(frame.size(), 10U + 1U + 2U);
  Parser parser;
  const auto frames = parse_all(parser, frame);
  ASSERT_EQ(frames.size(), 1U);
  const VisionPositionEstimate d = unpack_vision_position_estimate(frames[0].payload.view());
  EXPECT_EQ(d.usec, 0U);
  EXPECT_EQ(d.covariance[20], 0.0F);
  EXPECT_EQ(truncated_length(std::span<const std::uint8_t>()), 0U);
}

TEST(MavlinkTruncation, ZerosInsideThePayloadStay) {
  VisionPositionEstimate m;
  m.usec = 1;  // byte 0 nonzero, bytes 1..115 zero
  m.reset_counter = 1;  // last byte nonzero: nothing may be cut
  EXPECT_EQ(encode(m)[1], 117);
}

TEST(MavlinkFrame, EncodeRefusesWhatItCannotWrite) {
  Bytes small(20);
  EXPECT_EQ(encode_message(FrameHeader{}, Odometry{}, small).error().code, core::Errc::invalid_argument);
  FrameHeader signed_header;
  signed_header.incompat_flags = kIncompatSigned;
  Bytes out(kMaxFrameBytes);
  EXPECT_EQ(encode_message(signed_header, Heartbeat{}, out).error().code, core::Errc::invalid_argument);
  FrameHeader wide;
  wide.msgid = 1U << 24;
  EXPECT_EQ(encode_frame(wide, pack(Heartbeat{}).view(), 50, out).error().code, core::Errc::invalid_argument);
}

// --- parser robustness ----------------------------------------------------------------------

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

TEST(MavlinkParser, SkipsGarbageAroundFramesAndCountsIt) {
  const Bytes garbage{0x00, 0x11, 0xFE, 0x42, 0x99};
  Parser parser;
  const auto frames = parse_all(parser, concat({garbage, kRustHeartbeatV2, garbage, kRustHeartbeatV2}));
  EXPECT_EQ(frames.size(), 2U);
  EXPECT_EQ(parser.stats().skipped_bytes, 10U);
  EXPECT_EQ(parser.stats().bad_crc, 0U);
}

TEST(MavlinkParser, AFalseStartDoesNotHideTheFrameBehindIt) {
  // A stray 0xFD with a length byte that claims 200 bytes, then a real frame and some filler:
  // the candidate fails its checksum, and the search resumes one byte after the false magic.
  const Bytes false_start{0xFD, 200, 0, 0, 0, 1, 1, 0, 0, 0};
  Parser parser;
  const auto frames = parse_all(parser, concat({false_start, kRustHeartbeatV2, Bytes(200, 0x55)}));
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].header.seq, 239);
  EXPECT_EQ(parser.stats().bad_crc, 1U);
}

TEST(MavlinkParser, ABadChecksumIsCountedAndTheNextFrameStillArrives) {
  Bytes corrupt = kRustHeartbeatV2;
  corrupt[12] ^= 0x01;  // one payload bit
  Parser parser;
  const auto frames = parse_all(parser, concat({corrupt, kRustHeartbeatV2}));
  EXPECT_EQ(frames.size(), 1U);
  EXPECT_EQ(parser.stats().bad_crc, 1U);
  Bytes bad_sum = kRustHeartbeatV2;
  bad_sum.back() ^= 0x80;
  EXPECT_TRUE(parse_all(parser, bad_sum).empty());
  EXPECT_EQ(parser.stats().bad_crc, 2U);
}

TEST(MavlinkParser, ATruncatedFrameWaitsAndCompletesLater) {
  const Bytes frame = encode(distinctive_odometry());
  Parser parser;
  EXPECT_TRUE(parse_all(parser, Bytes(frame.begin(), frame.begin() + 100)).empty());
  EXPECT_EQ(parser.pending(), 100U);
  const auto frames = parse_all(parser, Bytes(frame.begin() + 100, frame.end()));
  EXPECT_EQ(frames.size(), 1U);
  EXPECT_EQ(parser.pending(), 0U);
}

TEST(MavlinkParser, EverySplitPointOfTwoFramesGivesBothFrames) {
  const Bytes stream = concat({encode(distinctive_odometry()), kRustHeartbeatV2});
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    Parser parser;
    auto frames = parse_all(parser, Bytes(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(cut)));
    const auto rest = parse_all(parser, Bytes(stream.begin() + static_cast<std::ptrdiff_t>(cut), stream.end()));
    frames.insert(frames.end(), rest.begin(), rest.end());
    ASSERT_EQ(frames.size(), 2U) << "cut at " << cut;
    EXPECT_EQ(frames[0].header.msgid, Odometry::kId);
    EXPECT_EQ(frames[1].header.msgid, Heartbeat::kId);
  }
  Parser bytewise;  // one byte per read, as a slow serial line gives them
  std::size_t count = 0;
  for (const std::uint8_t b : stream) bytewise.feed(std::span(&b, 1), [&](const Frame&) { ++count; });
  EXPECT_EQ(count, 2U);
}

TEST(MavlinkParser, UnknownIdsAreSkippedWholeAndCounted) {
  // rust-mavlink's COMMAND_LONG_TRUNCATED_V2 (see mavlink_crc_test.cpp): valid, but not ours.
  const Bytes command_long{0xFD, 30, 0, 0, 0, 0, 50, 76, 0, 0, 0, 0, 230, 66, 0, 64, 156, 69, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 255, 1, 188, 195};
  Parser parser;
  const auto frames = parse_all(parser, concat({command_long, kRustHeartbeatV2}));
  EXPECT_EQ(frames.size(), 1U);
  EXPECT_EQ(parser.stats().unknown_id, 1U);
  EXPECT_EQ(parser.stats().skipped_bytes, 0U);
}

TEST(MavlinkParser, UnknownIncompatFlagsDropTheFrame) {
  Bytes flagged = kRustHeartbeatV2;
  flagged[2] = 0x02;  // not defined by MAVLink 2: the receiver must discard
  Parser parser;
  EXPECT_TRUE(parse_all(parser, flagged).empty());
  EXPECT_EQ(parser.stats().bad_flags, 1U);
  EXPECT_EQ(parse_all(parser, kRustHeartbeatV2).size(), 1U);
}

TEST(MavlinkParser, SignedFramesAreDelimitedButTheirSignatureIsNotChecked) {
  // A signed frame has incompat flag 0x01 and 13 signature bytes after the checksum, and the
  // flag byte is covered by the checksum: build it by hand with our CRC.
  Bytes frame = kRustHeartbeatV2;
  frame[2] = kIncompatSigned;
  std::uint16_t crc = crc_accumulate(kCrcSeed, std::span(frame).subspan(1, 9 + 9));
  crc = crc_accumulate(crc, std::uint8_t{50});
  frame[19] = static_cast<std::uint8_t>(crc);
  frame[20] = static_cast<std::uint8_t>(crc >> 8);
  frame.insert(frame.end(), 13, 0xAB);
  Parser parser;
  const auto frames = parse_all(parser, concat({frame, kRustHeartbeatV2}));
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_TRUE(frames[0].has_signature);
  EXPECT_FALSE(frames[1].has_signature);
  EXPECT_EQ(parser.stats().signed_frames, 1U);
  EXPECT_EQ(parser.stats().skipped_bytes, 0U);
}

TEST(MavlinkParser, Mavlink1FramesAreSkippedAsBytes) {
  // rust-mavlink's HEARTBEAT_V1 (mavlink/tests/v1_encode_decode_tests.rs): 17 bytes, magic 0xFE.
  const Bytes v1{0xFE, 0x09, 0xEF, 0x01, 0x01, 0x00, 0x05, 0x00, 0x00, 0x00, 0x02, 0x03, 0x59, 0x03, 0x03, 0xF1, 0xD7};
  Parser parser;
  EXPECT_EQ(parse_all(parser, concat({v1, kRustHeartbeatV2})).size(), 1U);
  EXPECT_EQ(parser.stats().skipped_bytes, 17U);
  std::uint16_t crc = crc_accumulate(kCrcSeed, std::span(v1).subspan(1, 14));
  EXPECT_EQ(crc_accumulate(crc, std::uint8_t{50}), 0xD7F1) << "our CRC agrees with this frame too";
}

TEST(MavlinkParser, ALongerPayloadFromANewerDialectIsAcceptedAndItsExtraBytesIgnored) {
  Payload p = pack(rust_heartbeat());
  p.bytes[9] = 0x77;  // an extension field we do not know
  p.length = 10;
  Bytes out(kMaxFrameBytes);
  FrameHeader h;
  h.msgid = Heartbeat::kId;
  const auto n = encode_frame(h, p.view(), 50, out);
  ASSERT_TRUE(n);
  out.resize(*n);
  Parser parser;
  const auto frames = parse_all(parser, out);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].payload.length, 10);
  EXPECT_EQ(unpack_heartbeat(frames[0].payload.view()).custom_mode, 5U);
}

TEST(MavlinkParser, AStreamOfJunkNeverProducesAFrame) {
  // 64 KiB of a fixed LCG pattern salted with magic bytes: frames need a 16-bit checksum to
  // match by chance, so none should appear; the parser must not stall either.
  Bytes junk(65536);
  std::uint32_t x = 12345;
  for (std::uint8_t& b : junk) {
    x = x * 1103515245U + 12345U;
    b = (x >> 24) % 7 == 0 ? kMagicV2 : static_cast<std::uint8_t>(x >> 16);
  }
  Parser parser;
  const auto frames = parse_all(parser, junk);
  EXPECT_LE(frames.size(), 1U);
  const ParserStats& st = parser.stats();
  EXPECT_GT(st.bad_flags + st.bad_crc + st.unknown_id, 1000U) << "about one byte in seven is a false magic";
  EXPECT_GT(st.skipped_bytes, 10000U);
  EXPECT_LT(parser.pending(), kMaxFrameBytes);
}

}  // namespace
}  // namespace edgepose::codec::mavlink
