// SPDX-License-Identifier: Apache-2.0
// CanPoseSink over the mock bus: what goes on the wire per publish, the heartbeat schedule,
// failures, and a round trip through the decoder. Also over UdpCanBus on loopback.
#include <gtest/gtest.h>

#include "edgepose/codec/can_pose_codec.hpp"
#include "edgepose/core/time.hpp"
#include "edgepose/hal/mock/mock_can_bus.hpp"
#include "edgepose/hal/socketcan/can_pose_sink.hpp"
#include "edgepose/hal/socketcan/udp_can_bus.hpp"

namespace edgepose::hal::socketcan {
namespace {

using core::Errc;

core::PoseMsg sample_pose(std::uint64_t seq) {
  core::PoseMsg p;
  p.sequence = seq;
  p.status = core::PoseStatus::ok;
  p.quality = 0.5F;
  p.T_parent_child.translation() = Eigen::Vector3d(0.25 * static_cast<double>(seq), -1.0, 0.75);
  p.T_parent_child.linear() = Eigen::AngleAxisd(0.1 * static_cast<double>(seq), Eigen::Vector3d::UnitY()).toRotationMatrix();
  return p;
}

CanPoseSink::Config config(std::uint8_t node, std::int64_t heartbeat_ns) {
  CanPoseSink::Config c;
  c.layout.node_id = node;
  c.heartbeat_period_ns = heartbeat_ns;
  return c;
}

TEST(CanPoseSink, NeedsARunningBusAndAValidLayout) {
  mock::MockCanBus bus({});
  CanPoseSink sink(bus, config(1, 0));
  ASSERT_TRUE(sink.configure());
  EXPECT_EQ(sink.start().error().code, Errc::invalid_state) << "bus not started";
  CanPoseSink bad(bus, config(0, 0));
  EXPECT_EQ(bad.configure().error().code, Errc::invalid_config);
  CanPoseSink::Config quat = config(1, 0);
  quat.layout.angles = core::RotationConvention::quaternion_wxyz;
  CanPoseSink bad_angles(bus, quat);
  EXPECT_EQ(bad_angles.configure().error().code, Errc::invalid_config);
}

TEST(CanPoseSink, EachPublishSendsTheFourFramesOfOneSetInOrder) {
  mock::MockCanBus bus({});
  ASSERT_TRUE(bus.configure() && bus.start());
  CanPoseSink sink(bus, config(9, 0));
  ASSERT_TRUE(sink.configure() && sink.start());
  for (std::uint64_t i = 0; i < 3; ++i) ASSERT_TRUE(sink.publish(sample_pose(i)));
  ASSERT_EQ(bus.sent().size(), 12U);
  for (std::size_t i = 0; i < 12; ++i) {
    const std::uint32_t want_ids[] = {0x189, 0x289, 0x389, 0x489};
    EXPECT_EQ(bus.sent()[i].id, want_ids[i % 4]);
    EXPECT_EQ(bus.sent()[i].data[7], i / 4) << "sequence byte of frame " << i;
  }
  // And a consumer gets the poses back.
  codec::CanPoseDecoder decoder({9, core::RotationConvention::intrinsic_zyx});
  int complete = 0;
  for (const CanFrame& f : bus.sent()) {
    if (decoder.feed(f) == codec::CanPoseDecoder::Outcome::complete) {
      const core::PoseMsg want = sample_pose(static_cast<std::uint64_t>(complete));
      EXPECT_NEAR(decoder.reading().position_m[0], want.T_parent_child.translation().x(), 5e-5);
      ++complete;
    }
  }
  EXPECT_EQ(complete, 3);
  EXPECT_EQ(sink.stats().published, 3U);
  EXPECT_EQ(sink.can_stats().frames_sent, 12U);
}

TEST(CanPoseSink, HeartbeatBootUpAtStartThenOperationalWhenDueAndStoppedAtStop) {
  mock::MockCanBus bus({});
  ASSERT_TRUE(bus.configure() && bus.start());
  const std::int64_t period = 1'000'000'000;
  CanPoseSink sink(bus, config(5, period));
  ASSERT_TRUE(sink.configure() && sink.start());
  const std::int64_t t0 = core::monotonic_now_ns();
  ASSERT_EQ(bus.sent().size(), 1U);
  EXPECT_EQ(bus.sent()[0].id, 0x705U);
  EXPECT_EQ(bus.sent()[0].data[0], 0x00) << "boot-up";
  EXPECT_TRUE(sink.service(t0 + period / 2));
  EXPECT_EQ(bus.sent().size(), 1U) << "not due yet";
  EXPECT_TRUE(sink.service(t0 + period + 1'000'000));
  ASSERT_EQ(bus.sent().size(), 2U);
  EXPECT_EQ(bus.sent()[1].data[0], 0x05) << "operational";
  EXPECT_EQ(bus.sent()[1].data[1], 1) << "counter";
  EXPECT_TRUE(sink.service(t0 + period + 2'000'000));
  EXPECT_EQ(bus.sent().size(), 2U) << "the period restarts at the last heartbeat";
  ASSERT_TRUE(sink.stop());
  ASSERT_EQ(bus.sent().size(), 3U);
  EXPECT_EQ(bus.sent()[2].data[0], 0x04) << "stopped";
  EXPECT_EQ(sink.can_stats().heartbeats_sent, 3U);
  EXPECT_EQ(sink.service(t0).error().code, Errc::invalid_state);
}

TEST(CanPoseSink, BusOffIsDisconnectedAndCountedAndTheNextPublishWorks) {
  mock::MockCanBus bus({});
  ASSERT_TRUE(bus.configure() && bus.start());
  CanPoseSink sink(bus, config(1, 0));
  ASSERT_TRUE(sink.configure() && sink.start());
  bus.set_bus_off(true);
  auto r = sink.publish(sample_pose(1));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::disconnected);
  bus.set_bus_off(false);
  EXPECT_TRUE(sink.publish(sample_pose(2)));
  EXPECT_EQ(sink.stats().failed, 1U);
  EXPECT_EQ(sink.stats().published, 1U);
}

TEST(CanPoseSink, AFullBusIsAnIoErrorThatNamesTheFrameAndCountsAPartialSet) {
  mock::MockCanBus::Config c;
  c.tx_capacity = 6;  // the second pose fails at its third frame
  mock::MockCanBus bus(c);
  ASSERT_TRUE(bus.configure() && bus.start());
  CanPoseSink sink(bus, config(1, 0));
  ASSERT_TRUE(sink.configure() && sink.start());
  ASSERT_TRUE(sink.publish(sample_pose(0)));
  auto r = sink.publish(sample_pose(1));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::io_error);
  EXPECT_NE(r.error().message().find("0x381"), std::string_view::npos) << r.error().message();
  EXPECT_NE(r.error().message().find("overflow"), std::string_view::npos) << r.error().message();
  EXPECT_EQ(sink.can_stats().partial_sets, 1U);
}

TEST(CanPoseSink, OverUdpOnLoopbackTheReceiverDecodesThePoses) {
  UdpCanBus rx({});
  ASSERT_TRUE(rx.configure() && rx.start());
  UdpCanBus tx({"127.0.0.1", 0, "127.0.0.1", rx.bound_port()});
  ASSERT_TRUE(tx.configure() && tx.start());
  CanPoseSink sink(tx, config(2, 1'000'000'000));
  ASSERT_TRUE(sink.configure() && sink.start());
  for (std::uint64_t i = 0; i < 20; ++i) ASSERT_TRUE(sink.publish(sample_pose(i)));
  codec::CanPoseDecoder decoder({2, core::RotationConvention::intrinsic_zyx});
  int complete = 0;
  int heartbeats = 0;
  for (int n = 0; n < 81; ++n) {
    auto f = rx.receive(1'000'000'000);
    ASSERT_TRUE(f) << f.error().message();
    if (codec::decode_heartbeat(*f, {2, core::RotationConvention::intrinsic_zyx})) ++heartbeats;
    if (decoder.feed(*f) == codec::CanPoseDecoder::Outcome::complete) {
      const core::PoseMsg want = sample_pose(static_cast<std::uint64_t>(complete));
      EXPECT_EQ(decoder.reading().sequence, complete);
      EXPECT_NEAR(decoder.reading().position_m[0], want.T_parent_child.translation().x(), 5e-5);
      EXPECT_NEAR(decoder.reading().position_m[2], 0.75, 5e-5);
      ++complete;
    }
  }
  EXPECT_EQ(complete, 20);
  EXPECT_EQ(heartbeats, 1) << "the boot-up frame";
  EXPECT_EQ(decoder.torn_sets(), 0U);
}

}  // namespace
}  // namespace edgepose::hal::socketcan
