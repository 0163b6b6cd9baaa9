// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations after warm-up on the CAN hot paths: UdpCanBus send/receive on loopback,
// CanPoseSink::publish/service over the mock bus and over UdpCanBus, the codec and the decoder.
// One test expects a non-zero count, to show the counter sees this binary's allocations.
#include <gtest/gtest.h>

#include <memory>

#include "alloc_counter.hpp"
#include "edgepose/codec/can_pose_codec.hpp"
#include "edgepose/core/time.hpp"
#include "edgepose/hal/mock/mock_can_bus.hpp"
#include "edgepose/hal/socketcan/can_pose_sink.hpp"
#include "edgepose/hal/socketcan/udp_can_bus.hpp"

namespace edgepose::test {
namespace {

using hal::socketcan::CanPoseSink;
using hal::socketcan::UdpCanBus;

constexpr int kCycles = 200;

core::PoseMsg pose(int i) {
  core::PoseMsg p;
  p.sequence = static_cast<std::uint64_t>(i);
  p.status = core::PoseStatus::ok;
  p.T_parent_child.translation() = Eigen::Vector3d(0.01 * i, 1.0, -2.0);
  p.T_parent_child.linear() = Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

TEST(CanAllocations, CounterSeesThisBinarysAllocations) {
  AllocationScope scope(false);
  auto p = std::make_unique<int>(3);
  EXPECT_EQ(*p, 3);
  EXPECT_GT(scope.counted().total(), 0U);
}

TEST(CanAllocations, UdpSendAndReceiveOnLoopback) {
  UdpCanBus rx({});
  ASSERT_TRUE(rx.configure() && rx.start());
  UdpCanBus tx({"127.0.0.1", 0, "127.0.0.1", rx.bound_port()});
  ASSERT_TRUE(tx.configure() && tx.start());
  const hal::CanFrame f{0x181, false, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}, 0};
  for (int i = 0; i < 3; ++i) {  // warm-up
    ASSERT_TRUE(tx.send(f, 1'000'000));
    ASSERT_TRUE(rx.receive(1'000'000'000));
  }
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    ASSERT_TRUE(tx.send(f, 1'000'000));
    auto got = rx.receive(1'000'000'000);
    ASSERT_TRUE(got);
  }
  EXPECT_FALSE(rx.receive(0)) << "timeout path too";
  EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
}

TEST(CanAllocations, PoseSinkOverTheMockBus) {
  hal::mock::MockCanBus::Config c;
  c.tx_capacity = 6 * (kCycles + 10);  // four pose frames and up to two heartbeats per cycle
  hal::mock::MockCanBus bus(c);
  ASSERT_TRUE(bus.configure() && bus.start());
  CanPoseSink sink(bus, {{1, core::RotationConvention::intrinsic_zyx}, 1'000'000, 1'000'000});
  ASSERT_TRUE(sink.configure() && sink.start());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(sink.publish(pose(i)));
  codec::CanPoseDecoder decoder({1, core::RotationConvention::intrinsic_zyx});
  const std::int64_t t0 = core::monotonic_now_ns();
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    ASSERT_TRUE(sink.publish(pose(i)));
    ASSERT_TRUE(sink.service(t0 + i * 2'000'000));  // time runs 2 ms a cycle: a heartbeat each
  }
  for (const hal::CanFrame& f : bus.sent()) (void)decoder.feed(f);
  EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  EXPECT_GT(sink.can_stats().heartbeats_sent, kCycles / 2U) << "heartbeats were sent in the counted loop";
}

TEST(CanAllocations, PoseSinkOverUdp) {
  UdpCanBus rx({});
  ASSERT_TRUE(rx.configure() && rx.start());
  UdpCanBus tx({"127.0.0.1", 0, "127.0.0.1", rx.bound_port()});
  ASSERT_TRUE(tx.configure() && tx.start());
  CanPoseSink sink(tx, {{1, core::RotationConvention::fixed_xyz}, 0, 1'000'000});
  ASSERT_TRUE(sink.configure() && sink.start());
  ASSERT_TRUE(sink.publish(pose(0)));
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(rx.receive(1'000'000'000));
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    ASSERT_TRUE(sink.publish(pose(i)));
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(rx.receive(1'000'000'000));
  }
  EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
}

}  // namespace
}  // namespace edgepose::test
