// SPDX-License-Identifier: Apache-2.0
// Golden vectors for the Modbus register map. Every expected register value below was worked
// out by hand from IEEE 754 single precision and two's complement (the working is in the
// comments), not printed by the encoder; where libmodbus is built, its (correct) float getters
// are a second, independent reader.
#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <vector>

#include "edgepose/codec/modbus_register_map.hpp"

#ifdef EDGEPOSE_TEST_WITH_LIBMODBUS
#include <modbus.h>
#endif

namespace edgepose::codec {
namespace {

using core::RotationConvention;

// 123.456f = 1.929 x 2^6: sign 0, exponent 127 + 6 = 0x85, mantissa 0x76E979 -> 0x42F6E979.
constexpr std::uint32_t k123_456 = 0x42F6E979;

struct OrderCase {
  WordOrder order;
  std::array<std::uint16_t, 2> regs;
};
constexpr std::array<OrderCase, 4> kFloatCases = {{
    {WordOrder::abcd, {0x42F6, 0xE979}},
    {WordOrder::cdab, {0xE979, 0x42F6}},
    {WordOrder::badc, {0xF642, 0x79E9}},
    {WordOrder::dcba, {0x79E9, 0xF642}},
}};

TEST(ModbusWords, FloatGoldenVectorInEachOrder) {
  ASSERT_EQ(std::bit_cast<std::uint32_t>(123.456f), k123_456);
  for (const OrderCase& c : kFloatCases) {
    std::array<std::uint16_t, 2> regs{};
    put_f32(123.456f, c.order, regs);
    EXPECT_EQ(regs, c.regs) << to_string(c.order);
    EXPECT_EQ(get_f32(c.regs, c.order), 123.456f) << to_string(c.order);
  }
}

TEST(ModbusWords, SignedIntegerGoldenVector) {
  // -1234567 = -(0x0012D687) = 0xFFED2979 in two's complement.
  std::array<std::uint16_t, 2> regs{};
  put_u32(static_cast<std::uint32_t>(-1234567), WordOrder::abcd, regs);
  EXPECT_EQ(regs, (std::array<std::uint16_t, 2>{0xFFED, 0x2979}));
  put_u32(static_cast<std::uint32_t>(-1234567), WordOrder::dcba, regs);
  EXPECT_EQ(regs, (std::array<std::uint16_t, 2>{0x7929, 0xEDFF}));
  EXPECT_EQ(static_cast<std::int32_t>(get_u32(regs, WordOrder::dcba)), -1234567);
}

#ifdef EDGEPOSE_TEST_WITH_LIBMODBUS
TEST(ModbusWords, LibmodbusGettersReadWhatWeWrite) {
  using Getter = float (*)(const std::uint16_t*);
  const std::array<Getter, 4> getters = {modbus_get_float_abcd, modbus_get_float_cdab, modbus_get_float_badc,
                                         modbus_get_float_dcba};
  for (const OrderCase& c : kFloatCases) {
    std::array<std::uint16_t, 2> regs{};
    put_f32(-0.015625f, c.order, regs);
    EXPECT_EQ(getters[static_cast<std::size_t>(c.order)](regs.data()), -0.015625f) << to_string(c.order);
  }
}
#endif

TEST(ModbusWords, ParsesOrderNames) {
  EXPECT_EQ(parse_word_order("cdab"), WordOrder::cdab);
  EXPECT_FALSE(parse_word_order("CDAB"));
  EXPECT_FALSE(parse_word_order("abdc"));
}

Eigen::Isometry3d yaw_90_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.5, -1.25, 2.0);
  T.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

CellOutput output_for(const RegisterMapConfig& c) {
  CellOutput out;
  out.status = CellStatus::ok;
  out.sequence = 0x00010002;
  out.quality = 0.87654f;
  out.pose = to_fields(yaw_90_pose(), c.pose);
  return out;
}

std::vector<std::uint16_t> encode(const CellOutput& out, const RegisterMapConfig& c, bool* fits = nullptr) {
  std::vector<std::uint16_t> map(register_count(c), 0xAAAA);
  const bool ok = encode_output(out, c, map);
  if (fits != nullptr) *fits = ok;
  return map;
}

TEST(ModbusRegisterMap, Float32AbcdMillimetresDegreesGolden) {
  RegisterMapConfig c;
  c.pose = {RotationConvention::intrinsic_zyx, LengthUnit::mm, AngleUnit::deg};
  const auto map = encode(output_for(c), c);
  ASSERT_EQ(map.size(), 52u);
  EXPECT_EQ(map[reg::kMagic], 0x4550);
  // Descriptor: rotation 3 (intrinsic_zyx) | mm (8) | deg (16) | float32 (0) | abcd (0) = 27.
  EXPECT_EQ(map[reg::kEncoding], 27);
  EXPECT_EQ(map[reg::kQuality], 8765);  // 0.87654 x 10^4 rounded
  EXPECT_EQ(map[reg::kSequence], 0x0001);
  EXPECT_EQ(map[reg::kSequence + 1], 0x0002);
  // 500 = 1.953125 x 2^8 -> 0x43FA0000; -1250 = -1.220703125 x 2^10 -> 0xC49C4000;
  // 2000 = 1.953125 x 2^10 -> 0x44FA0000; U = 90 = 1.40625 x 2^6 -> 0x42B40000; V = W = 0.
  const std::vector<std::uint16_t> pose(map.begin() + reg::kPose, map.begin() + reg::kPose + 12);
  EXPECT_EQ(pose, (std::vector<std::uint16_t>{0x43FA, 0, 0xC49C, 0x4000, 0x44FA, 0, 0x42B4, 0, 0, 0, 0, 0}));
  EXPECT_EQ(map[reg::kPose + 12], 0);  // unused seventh slot (Euler angles have 3 values)
}

TEST(ModbusRegisterMap, Int32CdabWithOneDecimalGolden) {
  RegisterMapConfig c;
  c.pose = {RotationConvention::intrinsic_zyx, LengthUnit::mm, AngleUnit::deg};
  c.format = NumberFormat::int32;
  c.word_order = WordOrder::cdab;
  c.position_decimals = 1;
  c.rotation_decimals = 2;
  const auto map = encode(output_for(c), c);
  // 5000 = 0x00001388; -12500 = 0xFFFFCF2C; 20000 = 0x00004E20; 9000 = 0x00002328; low word first.
  const std::vector<std::uint16_t> pose(map.begin() + reg::kPose, map.begin() + reg::kPose + 8);
  EXPECT_EQ(pose, (std::vector<std::uint16_t>{0x1388, 0, 0xCF2C, 0xFFFF, 0x4E20, 0, 0x2328, 0}));
  EXPECT_EQ(map[reg::kSequence], 0x0002);  // the header follows the same word order
  EXPECT_EQ(map[reg::kSequence + 1], 0x0001);
}

TEST(ModbusRegisterMap, Int16QuaternionGolden) {
  RegisterMapConfig c;
  c.pose = {RotationConvention::quaternion_wxyz, LengthUnit::mm, AngleUnit::deg};
  c.format = NumberFormat::int16;
  c.rotation_decimals = 4;
  const auto map = encode(output_for(c), c);
  ASSERT_EQ(map.size(), 45u);
  // 500 = 0x01F4, -1250 = 0x10000 - 1250 = 0xFB1E, 2000 = 0x07D0;
  // q = (cos 45, 0, 0, sin 45) = 0.70711 x 10^4 = 7071 = 0x1B9F.
  const std::vector<std::uint16_t> pose(map.begin() + reg::kPose, map.end());
  EXPECT_EQ(pose, (std::vector<std::uint16_t>{0x01F4, 0xFB1E, 0x07D0, 0x1B9F, 0, 0, 0x1B9F}));
}

TEST(ModbusRegisterMap, ValueTooBigForInt16IsRefusedNotWrapped) {
  RegisterMapConfig c;
  c.format = NumberFormat::int16;
  c.position_decimals = 1;  // 2000 mm x 10 = 20000 fits, -1250 x 10 fits ...
  CellOutput out = output_for(c);
  out.pose.values[2] = 4000.0;  // ... 40000 does not
  bool fits = true;
  const auto map = encode(out, c, &fits);
  EXPECT_FALSE(fits);
  for (std::size_t i = reg::kPose; i < map.size(); ++i) EXPECT_EQ(map[i], 0) << i;
}

TEST(ModbusRegisterMap, NonFiniteFloatIsRefused) {
  RegisterMapConfig c;
  CellOutput out = output_for(c);
  out.pose.values[0] = std::numeric_limits<double>::quiet_NaN();
  bool fits = true;
  (void)encode(out, c, &fits);
  EXPECT_FALSE(fits);
}

TEST(ModbusRegisterMap, StatusWithoutPoseZeroesThePose) {
  RegisterMapConfig c;
  for (CellStatus s : {CellStatus::no_object, CellStatus::no_data, CellStatus::timeout, CellStatus::fault,
                       CellStatus::no_result}) {
    CellOutput out = output_for(c);
    out.status = s;
    const auto map = encode(out, c);
    EXPECT_EQ(map[reg::kStatus], static_cast<std::uint16_t>(s));
    for (std::size_t i = reg::kPose; i < map.size(); ++i) EXPECT_EQ(map[i], 0) << to_string(s);
  }
}

TEST(ModbusRegisterMap, EncoderLeavesTheCommandBlockAlone) {
  RegisterMapConfig c;
  const auto map = encode(output_for(c), c);
  for (std::uint16_t i = 0; i < reg::kCommandCount; ++i) EXPECT_EQ(map[i], 0xAAAA);
  EXPECT_EQ(map[3], 0);  // reserved
}

TEST(ModbusRegisterMap, RoundTripEveryFormatOrderAndConvention) {
  for (auto format : {NumberFormat::float32, NumberFormat::int32, NumberFormat::int16}) {
    for (auto order : {WordOrder::abcd, WordOrder::cdab, WordOrder::badc, WordOrder::dcba}) {
      for (auto rot : {RotationConvention::quaternion_wxyz, RotationConvention::rotation_vector, RotationConvention::fixed_xyz,
                       RotationConvention::intrinsic_zyx, RotationConvention::intrinsic_zyz}) {
        RegisterMapConfig c;
        c.pose = {rot, LengthUnit::mm, AngleUnit::deg};
        c.format = format;
        c.word_order = order;
        c.position_decimals = format == NumberFormat::int16 ? 0 : 3;
        c.rotation_decimals = format == NumberFormat::int16 ? 2 : 5;
        if (rot == RotationConvention::quaternion_wxyz && format == NumberFormat::int16) c.rotation_decimals = 4;
        CellOutput out = output_for(c);
        out.health.rejected = 0xDEADBEEF;
        out.latency_us = 123456;
        bool fits = false;
        const auto map = encode(out, c, &fits);
        ASSERT_TRUE(fits);
        const CellOutput back = decode_output(map, c);
        EXPECT_EQ(back.sequence, out.sequence);
        EXPECT_EQ(back.health.rejected, 0xDEADBEEFu);
        EXPECT_EQ(back.latency_us, 123456u);
        const double tol_pos = format == NumberFormat::int16 ? 0.5 : 1e-3;
        for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(back.pose.values[i], out.pose.values[i], tol_pos);
        const Eigen::Isometry3d T = from_fields(back.pose, c.pose);
        EXPECT_LT(Eigen::AngleAxisd(T.linear().transpose() * yaw_90_pose().linear()).angle(), 1e-3)
            << to_string(format) << ' ' << to_string(order) << ' ' << core::to_string(rot);
        const auto described = decode_encoding_descriptor(map[reg::kEncoding]);
        ASSERT_TRUE(described);
        EXPECT_EQ(described->format, format);
        EXPECT_EQ(described->word_order, order);
        EXPECT_EQ(described->pose.rotation, rot);
        EXPECT_EQ(described->rotation_decimals, c.rotation_decimals);
      }
    }
  }
}

TEST(ModbusRegisterMap, CommandsReadFromTheirOffsets) {
  const std::array<std::uint16_t, 3> block = {7, reg::kCtlTrigger | reg::kCtlNextObject, 42};
  const CellCommands cmd = decode_commands(block);
  EXPECT_EQ(cmd.heartbeat_in, 7);
  EXPECT_EQ(cmd.control, reg::kCtlTrigger | reg::kCtlNextObject);
  EXPECT_EQ(cmd.trigger_id, 42);
}

}  // namespace
}  // namespace edgepose::codec
