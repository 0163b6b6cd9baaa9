// SPDX-License-Identifier: Apache-2.0
// MAVLink checksum and message definitions: the CRC against its catalogue check value and
// against frames published by others, and every CRC_EXTRA and payload length re-derived here
// from the common.xml field lists by the rules of mavlink.io "Packet Serialization".
#include <gtest/gtest.h>

#include <algorithm>
#include <string_view>
#include <vector>

#include "edgepose/codec/mavlink_crc.hpp"
#include "edgepose/codec/mavlink_messages.hpp"

namespace edgepose::codec::mavlink {
namespace {

std::uint16_t crc_of(std::span<const std::uint8_t> bytes) { return crc_accumulate(kCrcSeed, bytes); }
std::uint16_t crc_of_text(std::uint16_t crc, std::string_view text) {
  return crc_accumulate(crc, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

TEST(MavlinkCrc, CatalogueCheckValue) {
  // CRC-16/MCRF4XX in the CRC RevEng catalogue: check = 0x6F91 for the ASCII bytes "123456789".
  EXPECT_EQ(crc_of_text(kCrcSeed, "123456789"), 0x6F91);
  EXPECT_EQ(crc_of({}), kCrcSeed);
}

TEST(MavlinkCrc, MatchesAPublishedMavlink1Heartbeat) {
  // A HEARTBEAT captured in the blog post "Mavlink" (brucebotstudio.com, 2015-10-17):
  // FE 09 4E 01 01 00 | 00 00 00 00 02 03 51 04 03 | 1C 7F. The checksum covers bytes 1..14 and
  // HEARTBEAT's crc_extra; it is sent low byte first.
  const std::vector<std::uint8_t> frame{0xFE, 0x09, 0x4E, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00,
                                        0x00, 0x02, 0x03, 0x51, 0x04, 0x03, 0x1C, 0x7F};
  std::uint16_t crc = crc_of(std::span(frame).subspan(1, 14));
  crc = crc_accumulate(crc, find_message(Heartbeat::kId)->crc_extra);
  EXPECT_EQ(crc, 0x7F1C);
}

// --- CRC_EXTRA and lengths from the message definitions -------------------------------------

struct Field {
  std::string_view type;  // as in common.xml; uint8_t_mavlink_version counts as uint8_t
  std::string_view name;
  std::uint8_t array_length = 0;  // 0: not an array
  bool extension = false;
};

std::size_t type_size(std::string_view type) {
  if (type == "uint64_t" || type == "int64_t" || type == "double") return 8;
  if (type == "uint32_t" || type == "int32_t" || type == "float") return 4;
  if (type == "uint16_t" || type == "int16_t") return 2;
  return 1;  // uint8_t, int8_t, char, uint8_t_mavlink_version
}

// Base fields by element size, largest first, stable (mavlink.io "Field Reordering").
std::vector<Field> wire_order_of_base_fields(const std::vector<Field>& xml) {
  std::vector<Field> base;
  for (const Field& f : xml) {
    if (!f.extension) base.push_back(f);
  }
  std::stable_sort(base.begin(), base.end(), [](const Field& a, const Field& b) { return type_size(a.type) > type_size(b.type); });
  return base;
}

// mavlink.io "CRC_EXTRA Calculation": CRC of "NAME ", then per base field in wire order
// "type " and "name " and, for arrays, the length as one byte; folded to 8 bits.
std::uint8_t derive_crc_extra(std::string_view message, const std::vector<Field>& xml) {
  std::uint16_t crc = crc_of_text(kCrcSeed, message);
  crc = crc_of_text(crc, " ");
  for (const Field& f : wire_order_of_base_fields(xml)) {
    const std::string_view type = f.type == "uint8_t_mavlink_version" ? "uint8_t" : f.type;
    crc = crc_of_text(crc, type);
    crc = crc_of_text(crc, " ");
    crc = crc_of_text(crc, f.name);
    crc = crc_of_text(crc, " ");
    if (f.array_length > 0) crc = crc_accumulate(crc, f.array_length);
  }
  return crc_extra_fold(crc);
}

std::size_t length_of(const std::vector<Field>& xml, bool with_extensions) {
  std::size_t n = 0;
  for (const Field& f : xml) {
    if (!f.extension || with_extensions) n += type_size(f.type) * std::max<std::size_t>(1, f.array_length);
  }
  return n;
}

// Field lists in XML order, copied by hand from common.xml / minimal.xml (mavlink.io message pages).
const std::vector<Field> kHeartbeat{{"uint8_t", "type"},        {"uint8_t", "autopilot"},
                                    {"uint8_t", "base_mode"},   {"uint32_t", "custom_mode"},
                                    {"uint8_t", "system_status"}, {"uint8_t_mavlink_version", "mavlink_version"}};
const std::vector<Field> kVisionPositionEstimate{
    {"uint64_t", "usec"}, {"float", "x"},     {"float", "y"},   {"float", "z"},
    {"float", "roll"},    {"float", "pitch"}, {"float", "yaw"}, {"float", "covariance", 21, true},
    {"uint8_t", "reset_counter", 0, true}};
const std::vector<Field> kOdometry{
    {"uint64_t", "time_usec"},  {"uint8_t", "frame_id"},   {"uint8_t", "child_frame_id"},
    {"float", "x"},             {"float", "y"},            {"float", "z"},
    {"float", "q", 4},          {"float", "vx"},           {"float", "vy"},
    {"float", "vz"},            {"float", "rollspeed"},    {"float", "pitchspeed"},
    {"float", "yawspeed"},      {"float", "pose_covariance", 21}, {"float", "velocity_covariance", 21},
    {"uint8_t", "reset_counter", 0, true}, {"uint8_t", "estimator_type", 0, true}, {"int8_t", "quality", 0, true}};
// COMMAND_LONG (#76): not sent by edgepose, used to check the derivation on a published frame.
const std::vector<Field> kCommandLong{{"uint8_t", "target_system"}, {"uint8_t", "target_component"},
                                      {"uint16_t", "command"},      {"uint8_t", "confirmation"},
                                      {"float", "param1"},          {"float", "param2"},
                                      {"float", "param3"},          {"float", "param4"},
                                      {"float", "param5"},          {"float", "param6"},
                                      {"float", "param7"}};

void expect_table_matches(std::uint32_t id, std::string_view name, const std::vector<Field>& xml) {
  const MessageInfo* info = find_message(id);
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(std::string_view(info->name), name);
  EXPECT_EQ(info->crc_extra, derive_crc_extra(name, xml)) << name;
  EXPECT_EQ(info->min_length, length_of(xml, false)) << name;
  EXPECT_EQ(info->max_length, length_of(xml, true)) << name;
}

TEST(MavlinkMessageTable, CrcExtraAndLengthsFollowFromTheDefinitions) {
  expect_table_matches(Heartbeat::kId, "HEARTBEAT", kHeartbeat);
  expect_table_matches(VisionPositionEstimate::kId, "VISION_POSITION_ESTIMATE", kVisionPositionEstimate);
  expect_table_matches(Odometry::kId, "ODOMETRY", kOdometry);
  EXPECT_EQ(find_message(76), nullptr) << "COMMAND_LONG is not a message edgepose decodes";
}

TEST(MavlinkMessageTable, DerivedValuesAgreeWithPublishedGeneratorOutput) {
  // The MAVLink C headers generated from common.xml (mavlink_msg_*.h, as rendered by the
  // ArduinoMavlink documentation) publish these; a second source beside our own derivation.
  EXPECT_EQ(derive_crc_extra("HEARTBEAT", kHeartbeat), 50);
  EXPECT_EQ(derive_crc_extra("ODOMETRY", kOdometry), 91);
  EXPECT_EQ(length_of(kOdometry, false), 230U);
  EXPECT_EQ(length_of(kOdometry, true), 233U);
}

TEST(MavlinkMessageTable, DerivationChecksAPublishedTruncatedCommandLongFrame) {
  // COMMAND_LONG_TRUNCATED_V2 from rust-mavlink's tests (mavlink/rust-mavlink,
  // mavlink/tests/v2_encode_decode_tests.rs): MAV_CMD_SET_MESSAGE_INTERVAL with the last three
  // zero bytes of its 33-byte payload truncated (len 30). Its checksum is 188, 195.
  const std::vector<std::uint8_t> frame{0xFD, 30, 0, 0, 0, 0, 50, 76, 0, 0,
                                        0, 0, 230, 66, 0, 64, 156, 69, 0, 0, 0, 0, 0, 0, 0, 0,
                                        0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 255, 1, 188, 195};
  ASSERT_EQ(frame.size(), 10U + 30U + 2U);
  std::uint16_t crc = crc_of(std::span(frame).subspan(1, 9 + 30));
  crc = crc_accumulate(crc, derive_crc_extra("COMMAND_LONG", kCommandLong));
  EXPECT_EQ(crc, 188 | (195 << 8));
  EXPECT_EQ(length_of(kCommandLong, true), 33U);
}

}  // namespace
}  // namespace edgepose::codec::mavlink
