// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations per publish() for the MAVLink sinks (UDP and serial, ODOMETRY and
// VISION_POSITION_ESTIMATE, heartbeats included) and per parser call. One test expects
// allocations (configure), to show the counter sees this library's.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "edgepose/hal/mavlink/mavlink_pose_sink.hpp"
#include "edgepose/hal/mock/mock_clock.hpp"
#include "mavlink_test_peers.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

using hal::mavlink::MavlinkPoseSink;
using hal::mavlink::MavlinkSerialPoseSink;
using hal::mavlink::MavlinkUdpPoseSink;
using hal::mavlink::PoseMessage;

constexpr int kWarmup = 3;
constexpr int kCycles = 200;

core::PoseMsg pose(int i) {
  core::PoseMsg p;
  // Every fifth pose is lost: the drop path and the reset_counter path run too.
  p.status = i % 5 == 4 ? core::PoseStatus::lost : core::PoseStatus::ok;
  p.T_parent_child.linear() = Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.T_parent_child.translation() = Eigen::Vector3d(i, 1, 2);
  p.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 0.01;
  return p;
}

void no_op() {}

/// `between` runs after each publish (draining the far end of a serial line), inside the scope.
template <typename Between = decltype(&no_op)>
void expect_free_publishes(MavlinkPoseSink& sink, hal::mock::MockClock& clock, Between between = &no_op) {
  for (int i = 0; i < kWarmup; ++i) ASSERT_TRUE(sink.publish(pose(i)));
  const std::uint64_t before = sink.mavlink_stats().heartbeats;
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    clock.advance_ns(250'000'000);  // 4 Hz: a heartbeat every fourth call
    auto r = sink.publish(pose(i));
    ASSERT_TRUE(r) << "publish " << i << ": " << core::to_string(r.error().code) << " " << r.error().message();
    between();
  }
  EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  EXPECT_GT(sink.mavlink_stats().heartbeats, before) << "heartbeats were part of the measured calls";
}

TEST(MavlinkAllocations, UdpOdometryPublish) {
  UdpReceiver gcs;
  hal::mock::MockClock clock(0);
  MavlinkUdpPoseSink::Config config;
  config.udp.peer_port = gcs.port();
  MavlinkUdpPoseSink sink(config, &clock);
  ASSERT_TRUE(sink.configure() && sink.start());
  expect_free_publishes(sink, clock);
}

TEST(MavlinkAllocations, UdpVisionPositionEstimatePublish) {
  UdpReceiver gcs;
  hal::mock::MockClock clock(0);
  MavlinkUdpPoseSink::Config config;
  config.udp.peer_port = gcs.port();
  config.mavlink.message = PoseMessage::vision_position_estimate;
  MavlinkUdpPoseSink sink(config, &clock);
  ASSERT_TRUE(sink.configure() && sink.start());
  expect_free_publishes(sink, clock);
}

TEST(MavlinkAllocations, SerialOdometryPublish) {
  SocatPtyPair line(scratch_dir("mavlink-alloc-pty"));
  hal::mock::MockClock clock(0);
  MavlinkSerialPoseSink::Config config;
  config.serial.device = line.a();
  MavlinkSerialPoseSink sink(config, &clock);
  ASSERT_TRUE(sink.configure() && sink.start());
  hal::mavlink::SerialChannel reader({line.b(), 921600, 20'000'000});
  ASSERT_TRUE(reader.open());
  // Drain B between calls so the line never fills (about 180 frames do, with nobody reading).
  std::array<std::uint8_t, 4096> drain{};
  expect_free_publishes(sink, clock, [&] { (void)reader.read(drain, 0); });
}

TEST(MavlinkAllocations, ParserFeedAndDecode) {
  std::vector<std::uint8_t> stream(codec::mavlink::kMaxFrameBytes);
  const auto n = codec::mavlink::encode_message(codec::mavlink::FrameHeader{}, codec::mavlink::Odometry{}, stream);
  ASSERT_TRUE(n);
  stream.resize(*n);
  stream.insert(stream.begin(), {0x01, 0xFD, 0x02});  // garbage and a false start
  codec::mavlink::Parser parser;
  std::size_t frames = 0;
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    parser.feed(stream, [&](const codec::mavlink::Frame& f) {
      if (codec::mavlink::unpack(f.header.msgid, f.payload.view())) ++frames;
    });
  }
  EXPECT_EQ(scope.counted().total(), 0U);
  EXPECT_EQ(frames, static_cast<std::size_t>(kCycles));
}

TEST(MavlinkAllocations, ConfigureAllocatesAndTheCounterSeesIt) {
  UdpReceiver gcs;
  AllocationScope scope(false);
  MavlinkUdpPoseSink::Config config;
  config.udp.peer_port = gcs.port();
  auto sink = std::make_unique<MavlinkUdpPoseSink>(config);  // the channel and the strings
  ASSERT_TRUE(sink->configure());
  EXPECT_GT(scope.counted().total(), 0U);
}

}  // namespace
}  // namespace edgepose::test
