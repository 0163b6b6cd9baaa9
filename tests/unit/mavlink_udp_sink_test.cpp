// SPDX-License-Identifier: Apache-2.0
// MavlinkUdpPoseSink on loopback: a plain socket receives what the sink sent and our parser
// checks it: frames, heartbeat timing on a mock clock, poses that must not be sent,
// reset_counter, the VISION_POSITION_ESTIMATE option, and a peer that is not there.
#include <gtest/gtest.h>

#include <cmath>

#include "edgepose/codec/mavlink_messages.hpp"
#include "edgepose/hal/mavlink/mavlink_pose_sink.hpp"
#include "edgepose/hal/mock/mock_clock.hpp"
#include "mavlink_test_peers.hpp"

namespace edgepose::hal::mavlink {
namespace {

namespace mav = codec::mavlink;
using core::Errc;
using core::PoseStatus;

core::PoseMsg pose(PoseStatus status, double y = 2.0) {
  core::PoseMsg p;
  p.status = status;
  p.T_parent_child.translation() = Eigen::Vector3d(1.0, y, 3.0);
  p.t_capture_ns = 7'000'000'000;
  p.quality = 0.5F;
  return p;
}

MavlinkUdpPoseSink::Config config_for(std::uint16_t port) {
  MavlinkUdpPoseSink::Config c;
  c.udp.peer_address = "127.0.0.1";
  c.udp.peer_port = port;
  c.udp.bind_address = "127.0.0.1";
  return c;
}

std::vector<std::uint32_t> ids(const std::vector<mav::Frame>& frames) {
  std::vector<std::uint32_t> out;
  for (const auto& f : frames) out.push_back(f.header.msgid);
  return out;
}

TEST(MavlinkUdpPoseSink, SendsAHeartbeatThenOdometryInFrdWithOurIds) {
  test::UdpReceiver gcs;
  mock::MockClock clock(0);
  auto config = config_for(gcs.port());
  config.mavlink.system_id = 7;
  MavlinkUdpPoseSink sink(config, &clock);
  ASSERT_TRUE(sink.configure() && sink.start());
  EXPECT_EQ(sink.backend(), "mavlink-udp");
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(sink.publish(pose(PoseStatus::ok)));
  const auto frames = gcs.frames(4);
  ASSERT_EQ(ids(frames), (std::vector<std::uint32_t>{0, 331, 331, 331}));
  EXPECT_EQ(gcs.datagrams(), 4U) << "one frame per datagram";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].header.seq, i) << "one sequence over all frames";
    EXPECT_EQ(frames[i].header.sysid, 7);
    EXPECT_EQ(frames[i].header.compid, 197);
  }
  const mav::Heartbeat hb = mav::unpack_heartbeat(frames[0].payload.view());
  EXPECT_EQ(hb.type, mav::kMavTypeOnboardController);
  EXPECT_EQ(hb.autopilot, mav::kMavAutopilotInvalid);
  EXPECT_EQ(hb.system_status, mav::kMavStateActive);
  const mav::Odometry o = mav::unpack_odometry(frames[1].payload.view());
  EXPECT_FLOAT_EQ(o.x, 1.0F);
  EXPECT_FLOAT_EQ(o.y, -2.0F);
  EXPECT_FLOAT_EQ(o.z, -3.0F);
  EXPECT_EQ(o.time_usec, 7'000'000U);
  EXPECT_EQ(o.quality, 50);
  EXPECT_EQ(o.estimator_type, mav::kMavEstimatorTypeLidar);
  EXPECT_EQ(sink.stats().published, 3U);
  EXPECT_EQ(sink.mavlink_stats().heartbeats, 1U);
  EXPECT_EQ(gcs.stats().bad_crc, 0U);
}

TEST(MavlinkUdpPoseSink, HeartbeatGoesOutOncePerPeriod) {
  test::UdpReceiver gcs;
  mock::MockClock clock(1'000);
  MavlinkUdpPoseSink sink(config_for(gcs.port()), &clock);
  ASSERT_TRUE(sink.configure() && sink.start());
  for (int i = 0; i < 6; ++i) {  // t = 0, 0.4, ..., 2.0 s after start
    ASSERT_TRUE(sink.publish(pose(PoseStatus::ok)));
    clock.advance_ns(400'000'000);
  }
  const auto frames = gcs.frames(6 + 2);
  // Due at 0 (sent before pose 0), at 1.0 (sent at 1.2, before pose 3), then at 2.2: not yet.
  EXPECT_EQ(ids(frames), (std::vector<std::uint32_t>{0, 331, 331, 331, 0, 331, 331, 331}));
  EXPECT_EQ(sink.mavlink_stats().heartbeats, 2U);
}

TEST(MavlinkUdpPoseSink, UnusablePosesAreNeverSentAndAReInitialisationBumpsResetCounter) {
  test::UdpReceiver gcs;
  mock::MockClock clock(0);
  MavlinkUdpPoseSink sink(config_for(gcs.port()), &clock);
  ASSERT_TRUE(sink.configure() && sink.start());
  ASSERT_TRUE(sink.publish(pose(PoseStatus::ok, 1.0)));
  for (PoseStatus s : {PoseStatus::lost, PoseStatus::no_target, PoseStatus::fault}) {
    clock.advance_ns(1'100'000'000);  // a heartbeat per call: it must say critical
    ASSERT_TRUE(sink.publish(pose(s, 99.0))) << "a status-only message is accepted";
  }
  ASSERT_TRUE(sink.publish(pose(PoseStatus::degenerate, 4.0)));  // usable again
  ASSERT_TRUE(sink.publish(pose(PoseStatus::ok, 5.0)));
  const auto frames = gcs.frames(4 + 3);
  ASSERT_EQ(ids(frames), (std::vector<std::uint32_t>{0, 331, 0, 0, 0, 331, 331}));
  for (int i = 2; i <= 4; ++i) EXPECT_EQ(mav::unpack_heartbeat(frames[i].payload.view()).system_status, mav::kMavStateCritical);
  const mav::Odometry first = mav::unpack_odometry(frames[1].payload.view());
  const mav::Odometry again = mav::unpack_odometry(frames[5].payload.view());
  const mav::Odometry next = mav::unpack_odometry(frames[6].payload.view());
  EXPECT_FLOAT_EQ(first.y, -1.0F);
  EXPECT_EQ(first.reset_counter, 0);
  EXPECT_FLOAT_EQ(again.y, -4.0F) << "no frame ever carried the stale y = 99";
  EXPECT_EQ(again.reset_counter, 1);
  EXPECT_EQ(next.reset_counter, 1);
  EXPECT_EQ(sink.stats().dropped, 3U);
  EXPECT_EQ(sink.stats().published, 3U);
  EXPECT_EQ(sink.mavlink_stats().resets, 1U);
}

TEST(MavlinkUdpPoseSink, LostBeforeTheFirstPoseIsNoReset) {
  test::UdpReceiver gcs;
  MavlinkUdpPoseSink sink(config_for(gcs.port()));
  ASSERT_TRUE(sink.configure() && sink.start());
  ASSERT_TRUE(sink.publish(pose(PoseStatus::lost)));
  ASSERT_TRUE(sink.publish(pose(PoseStatus::ok)));
  const auto frames = gcs.frames(2);
  ASSERT_EQ(ids(frames), (std::vector<std::uint32_t>{0, 331}));
  EXPECT_EQ(mav::unpack_heartbeat(frames[0].payload.view()).system_status, mav::kMavStateCritical);
  EXPECT_EQ(mav::unpack_odometry(frames[1].payload.view()).reset_counter, 0);
}

TEST(MavlinkUdpPoseSink, VisionPositionEstimateOption) {
  test::UdpReceiver gcs;
  auto config = config_for(gcs.port());
  config.mavlink.message = PoseMessage::vision_position_estimate;
  config.mavlink.heartbeat_period_ns = 0;  // no heartbeat at all
  MavlinkUdpPoseSink sink(config);
  ASSERT_TRUE(sink.configure() && sink.start());
  core::PoseMsg p = pose(PoseStatus::ok);
  p.T_parent_child.linear() = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_TRUE(sink.publish(p));
  const auto frames = gcs.frames(1);
  ASSERT_EQ(ids(frames), (std::vector<std::uint32_t>{102}));
  const mav::VisionPositionEstimate v = mav::unpack_vision_position_estimate(frames[0].payload.view());
  EXPECT_NEAR(v.yaw, -0.25, 1e-6);
  EXPECT_FLOAT_EQ(v.z, -3.0F);
  EXPECT_TRUE(std::isnan(v.covariance[0]));
}

TEST(MavlinkUdpPoseSink, AnAbsentPeerIsReportedAsDisconnectedQuicklyAndCounted) {
  std::uint16_t closed_port = 0;
  {
    test::UdpReceiver gone;  // take a free port, then close it: nobody listens there
    closed_port = gone.port();
  }
  MavlinkUdpPoseSink sink(config_for(closed_port));
  ASSERT_TRUE(sink.configure() && sink.start());
  const std::int64_t t0 = core::monotonic_now_ns();
  int disconnected = 0;
  for (int i = 0; i < 20; ++i) {
    auto r = sink.publish(pose(PoseStatus::ok));
    if (!r) {
      EXPECT_EQ(r.error().code, Errc::disconnected) << r.error().message();
      ++disconnected;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // let the ICMP error arrive
  }
  EXPECT_LT(core::monotonic_now_ns() - t0, core::kNsPerS) << "never blocks";
  EXPECT_GT(disconnected, 0);
  EXPECT_EQ(sink.stats().failed, static_cast<std::uint64_t>(disconnected));
  EXPECT_EQ(sink.stats().published + sink.stats().failed, 20U);
}

TEST(MavlinkUdpPoseSink, BadSettingsFailAtConfigureNamingTheField) {
  auto config = config_for(14550);
  config.udp.peer_address = "not-an-ip";
  MavlinkUdpPoseSink bad_address(config);
  auto r = bad_address.configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_config);
  EXPECT_NE(r.error().message().find("not-an-ip"), std::string_view::npos);
  auto zero = config_for(14550);
  zero.mavlink.system_id = 0;
  MavlinkUdpPoseSink broadcast(zero);
  EXPECT_EQ(broadcast.configure().error().code, Errc::invalid_config);
}

}  // namespace
}  // namespace edgepose::hal::mavlink
