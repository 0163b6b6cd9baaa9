// SPDX-License-Identifier: Apache-2.0
// docs/edgepose.dbc against the encoder: every signal the DBC describes, decoded with the DBC's
// own start bit, length, byte order, sign, factor and offset, gives back the PoseMsg that went in.
// Also the DBC reader on hand-made Motorola vectors and on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "edgepose/codec/can_pose_codec.hpp"
#include "edgepose/codec/dbc_file.hpp"

namespace edgepose::codec {
namespace {

const DbcFile& project_dbc() {
  static const DbcFile file = [] {
    auto f = load_dbc(EDGEPOSE_SOURCE_DIR "/docs/edgepose.dbc");
    if (!f) ADD_FAILURE() << f.error().message();
    return f ? *f : DbcFile{};
  }();
  return file;
}

double phys(const DbcMessage& m, const char* signal, const hal::CanFrame& f) {
  const DbcSignal* s = m.signal(signal);
  if (s == nullptr) {
    ADD_FAILURE() << m.name << " has no signal " << signal;
    return std::nan("");
  }
  return physical_value(*s, f.data);
}

TEST(CanDbc, DescribesTheFiveFramesOfNodeOne) {
  const DbcFile& dbc = project_dbc();
  ASSERT_EQ(dbc.messages.size(), 5U);
  const CanPoseLayout layout{1, core::RotationConvention::intrinsic_zyx};
  for (auto frame : {CanPoseFrame::position_xy, CanPoseFrame::position_z_status, CanPoseFrame::angles, CanPoseFrame::quaternion}) {
    const DbcMessage* m = dbc.message(can_id(layout, frame));
    ASSERT_NE(m, nullptr) << "id 0x" << std::hex << can_id(layout, frame);
    EXPECT_EQ(m->dlc, 8U);
    const DbcSignal* seq = m->signal("Sequence");
    ASSERT_NE(seq, nullptr) << m->name;
    EXPECT_EQ(seq->start_bit, 56U);
  }
  const DbcMessage* hb = dbc.message(heartbeat_id(layout));
  ASSERT_NE(hb, nullptr);
  EXPECT_EQ(hb->dlc, 2U);
  // Spot checks against the file's text (not the reader's defaults).
  const DbcSignal* x = dbc.message("EP_POSITION_XY")->signal("PosX");
  ASSERT_NE(x, nullptr);
  EXPECT_EQ(x->length, 24U);
  EXPECT_TRUE(x->little_endian);
  EXPECT_TRUE(x->is_signed);
  EXPECT_DOUBLE_EQ(x->factor, 0.1);
  EXPECT_EQ(x->unit, "mm");
  const DbcSignal* status = dbc.message("EP_POSITION_Z_STATUS")->signal("Status");
  ASSERT_NE(status, nullptr);
  ASSERT_EQ(status->values.size(), 5U);
  EXPECT_EQ(status->values[4].first, static_cast<std::int64_t>(core::PoseStatus::fault));
  EXPECT_EQ(status->values[4].second, "fault");
}

TEST(CanDbc, DecodesTheEncodersFramesToThePoseThatWentIn) {
  const DbcFile& dbc = project_dbc();
  const CanPoseLayout layout{1, core::RotationConvention::intrinsic_zyx};
  const DbcMessage* mxy = dbc.message(0x181);
  const DbcMessage* mzs = dbc.message(0x281);
  const DbcMessage* man = dbc.message(0x381);
  const DbcMessage* mq = dbc.message(0x481);
  ASSERT_TRUE(mxy && mzs && man && mq);
  for (int i = 0; i < 30; ++i) {
    core::PoseMsg p;
    p.T_parent_child = Eigen::Isometry3d::Identity();
    p.T_parent_child.translate(Eigen::Vector3d(1.7 * i - 20.0, -0.033 * i, 400.0 - 27.0 * i));
    p.T_parent_child.rotate(Eigen::AngleAxisd(0.21 * i - 3.1, Eigen::Vector3d(0.2 * i - 3, 1, -0.5).normalized()));
    p.sequence = 1000 + static_cast<std::uint64_t>(i) * 13;
    p.status = static_cast<core::PoseStatus>(i % 5);
    p.degenerate_axes = static_cast<std::uint8_t>((i * 7) % 64);
    p.quality = static_cast<float>(i % 11) / 10.0F;
    p.latency_ns = static_cast<std::int64_t>(i) * 8'000'000;
    const CanPoseFrames f = encode_pose(p, layout);
    const Eigen::Vector3d t = p.T_parent_child.translation();

    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(phys(*dbc.message(f[k].id), "Sequence", f[k]), static_cast<double>(p.sequence % 256));
    EXPECT_NEAR(phys(*mxy, "PosX", f[0]), t.x() * 1000.0, 0.05 + 1e-9);
    EXPECT_NEAR(phys(*mxy, "PosY", f[0]), t.y() * 1000.0, 0.05 + 1e-9);
    EXPECT_NEAR(phys(*mzs, "PosZ", f[1]), t.z() * 1000.0, 0.05 + 1e-9);
    EXPECT_EQ(phys(*mxy, "LatencyMs", f[0]), static_cast<double>(i * 8));
    EXPECT_EQ(phys(*mzs, "Status", f[1]), static_cast<double>(p.status));
    EXPECT_EQ(phys(*mzs, "DegenerateAxes", f[1]), static_cast<double>(p.degenerate_axes));
    EXPECT_NEAR(phys(*mzs, "Quality", f[1]), p.quality, 0.0025 + 1e-6);
    EXPECT_EQ(phys(*mzs, "Flags", f[1]), 0.0);
    // Quaternion from Eigen (independent of the codec's rotation code), sign chosen so w >= 0.
    Eigen::Quaterniond q(p.T_parent_child.linear());
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    EXPECT_NEAR(phys(*mq, "QuatW", f[3]), q.w(), 0.0000625 + 1e-12);
    EXPECT_NEAR(phys(*mq, "QuatX", f[3]), q.x(), 0.0000625 + 1e-12);
    EXPECT_NEAR(phys(*mq, "QuatY", f[3]), q.y(), 0.0000625 + 1e-12);
    EXPECT_NEAR(phys(*mq, "QuatZ", f[3]), q.z(), 0.0000625 + 1e-12);
    // Angles: rebuild R = Rz(u) Ry(v) Rx(w) with Eigen from the DBC's degrees.
    const double d2r = std::numbers::pi / 180.0;
    EXPECT_EQ(phys(*man, "AngleConvention", f[2]), 3.0);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(phys(*man, "Angle1", f[2]) * d2r, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(phys(*man, "Angle2", f[2]) * d2r, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(phys(*man, "Angle3", f[2]) * d2r, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::AngleAxisd err(R.transpose() * p.T_parent_child.linear());
    EXPECT_LT(std::abs(err.angle()), 3 * 0.005 * d2r + 1e-9) << "pose " << i;
  }
}

TEST(CanDbc, HeartbeatSignals) {
  const DbcMessage* hb = project_dbc().message("EP_HEARTBEAT");
  ASSERT_NE(hb, nullptr);
  const hal::CanFrame f = encode_heartbeat({1, core::RotationConvention::intrinsic_zyx}, CanNmtState::pre_operational, 200);
  EXPECT_EQ(f.id, hb->id);
  EXPECT_EQ(phys(*hb, "NmtState", f), 127.0);
  EXPECT_EQ(phys(*hb, "HeartbeatCounter", f), 200.0);
}

// Motorola (@0) vectors by hand from the DBC bit numbering: the start bit is the MSB; bits run
// 7..0 in byte 0, then 15..8 in byte 1.
//   "7|16@0+": MSB = byte0 bit7 -> bytes 12 34 = 0x1234.
//   "11|12@0-": MSB = byte1 bit3, then byte1 bits 2..0, then byte2 -> bytes xx 0A BC = 0xABC,
//   signed 12-bit: 0xABC - 0x1000 = -1348; factor 0.5, offset 10 -> -664.
//   "8|4@1+" (Intel): byte1 bits 0..3 -> 0x0A -> 10.
TEST(DbcReader, MotorolaAndIntelHandVectors) {
  auto dbc = parse_dbc(
      "BO_ 2147484672 TEST: 8 X\n"  // 0x80000400: extended id 0x400
      " SG_ Big16 : 7|16@0+ (1,0) [0|65535] \"\" Y\n"
      " SG_ Big12 : 11|12@0- (0.5,10) [-1000|1000] \"V\" Y\n"
      " SG_ Nib : 8|4@1+ (1,0) [0|15] \"\" Y\n");
  ASSERT_TRUE(dbc) << dbc.error().message();
  const DbcMessage* m = dbc->message(0x400, true);
  ASSERT_NE(m, nullptr);
  const std::array<std::uint8_t, 8> a{0x12, 0x34, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(raw_value(*m->signal("Big16"), a), 0x1234);
  const std::array<std::uint8_t, 8> b{0x00, 0x0A, 0xBC, 0, 0, 0, 0, 0};
  EXPECT_EQ(raw_value(*m->signal("Big12"), b), -1348);
  EXPECT_DOUBLE_EQ(physical_value(*m->signal("Big12"), b), -664.0);
  EXPECT_EQ(m->signal("Big12")->unit, "V");
  EXPECT_EQ(raw_value(*m->signal("Nib"), b), 0x0A);
}

TEST(DbcReader, BadLinesAreRejectedWithTheirLineNumber) {
  auto orphan = parse_dbc("VERSION \"\"\n SG_ A : 0|8@1+ (1,0) [0|1] \"\" X\n");
  ASSERT_FALSE(orphan);
  EXPECT_EQ(orphan.error().code, core::Errc::corrupt_data);
  EXPECT_NE(orphan.error().message().find("line 2"), std::string_view::npos) << orphan.error().message();
  EXPECT_FALSE(parse_dbc("BO_ 1 M: 8 X\n SG_ A : 60|8@1+ (1,0) [0|1] \"\" X\n")) << "past 64 bits";
  EXPECT_FALSE(parse_dbc("BO_ 1 M: 8 X\n SG_ A : 0|8@2+ (1,0) [0|1] \"\" X\n")) << "byte order 2";
  EXPECT_FALSE(parse_dbc("BO_ 1 M: 9 X\n")) << "dlc 9";
  EXPECT_EQ(load_dbc("/nonexistent/x.dbc").error().code, core::Errc::not_found);
}

}  // namespace
}  // namespace edgepose::codec
