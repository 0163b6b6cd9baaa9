// SPDX-License-Identifier: Apache-2.0
// MavlinkSerialPoseSink over a real pty pair made by socat: the sink writes end A, a
// SerialChannel reads end B, and the parser checks the frames. Also: a writer whose reader
// never reads stops at the write timeout instead of blocking, and bad settings fail early.
#include <gtest/gtest.h>

#include "edgepose/codec/mavlink_messages.hpp"
#include "edgepose/hal/mavlink/mavlink_pose_sink.hpp"
#include "mavlink_test_peers.hpp"
#include "test_files.hpp"

namespace edgepose::hal::mavlink {
namespace {

namespace mav = codec::mavlink;
using core::Errc;

core::PoseMsg ok_pose(double x) {
  core::PoseMsg p;
  p.status = core::PoseStatus::ok;
  p.T_parent_child.translation() = Eigen::Vector3d(x, 1.0, 2.0);
  return p;
}

MavlinkSerialPoseSink::Config serial_config(const std::string& device) {
  MavlinkSerialPoseSink::Config c;
  c.serial.device = device;
  c.serial.baud = 57600;
  c.serial.write_timeout_ns = 20'000'000;
  return c;
}

TEST(MavlinkSerialPoseSink, FramesCrossAPtyPairIntact) {
  test::SocatPtyPair line(test::scratch_dir("mavlink-pty"));
  MavlinkSerialPoseSink sink(serial_config(line.a()));
  ASSERT_TRUE(sink.configure() && sink.start()) << line.a();
  EXPECT_EQ(sink.backend(), "mavlink-serial");
  SerialChannel reader({line.b(), 57600, 20'000'000});
  ASSERT_TRUE(reader.open());
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(sink.publish(ok_pose(i)));
  mav::Parser parser;
  const auto frames = test::collect_frames(parser, 21, 3000, [&](std::vector<std::uint8_t>& buf) {
    auto n = reader.read(buf, 50'000'000);
    return n ? *n : 0;
  });
  ASSERT_EQ(frames.size(), 21U) << "1 heartbeat + 20 odometry; bad crc " << parser.stats().bad_crc;
  EXPECT_EQ(frames[0].header.msgid, mav::Heartbeat::kId);
  for (int i = 0; i < 20; ++i) {
    const auto& f = frames[static_cast<std::size_t>(i) + 1];
    ASSERT_EQ(f.header.msgid, mav::Odometry::kId);
    EXPECT_FLOAT_EQ(mav::unpack_odometry(f.payload.view()).x, static_cast<float>(i));
  }
  EXPECT_EQ(parser.stats().bad_crc, 0U);
  EXPECT_EQ(parser.stats().skipped_bytes, 0U) << "raw mode: no byte added or changed";
}

TEST(MavlinkSerialPoseSink, AStalledLineTimesOutInsteadOfBlocking) {
  test::SocatPtyPair line(test::scratch_dir("mavlink-pty-stall"));
  MavlinkSerialPoseSink sink(serial_config(line.a()));
  ASSERT_TRUE(sink.configure() && sink.start());
  // Nobody reads B: the pty and socat buffers fill, then writes must give up after 20 ms.
  std::int64_t worst_ns = 0;
  core::Errc code = Errc::ok;
  for (int i = 0; i < 20000 && code == Errc::ok; ++i) {
    const std::int64_t t0 = core::monotonic_now_ns();
    auto r = sink.publish(ok_pose(i));
    worst_ns = std::max(worst_ns, core::monotonic_now_ns() - t0);
    if (!r) code = r.error().code;
  }
  EXPECT_EQ(code, Errc::timeout);
  EXPECT_LT(worst_ns, 200'000'000) << "one publish took " << worst_ns << " ns";
  EXPECT_EQ(sink.stats().failed, 1U);
}

TEST(MavlinkSerialPoseSink, BadSettingsFailAtConfigure) {
  auto missing = serial_config("/dev/does-not-exist-mavlink");
  MavlinkSerialPoseSink absent(missing);
  auto r = absent.configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::not_found);
  EXPECT_NE(r.error().message().find("/dev/does-not-exist-mavlink"), std::string_view::npos);
  auto odd = serial_config("/dev/null");
  odd.serial.baud = 12345;
  MavlinkSerialPoseSink odd_baud(odd);
  EXPECT_EQ(odd_baud.configure().error().code, Errc::invalid_config);
  MavlinkSerialPoseSink not_a_tty(serial_config("/dev/null"));
  EXPECT_EQ(not_a_tty.configure().error().code, Errc::io_error);
}

}  // namespace
}  // namespace edgepose::hal::mavlink
