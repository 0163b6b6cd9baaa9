// SPDX-License-Identifier: Apache-2.0
// SocketCanBus on a real kernel CAN stack (vcan0), run inside the CAN VM by tests/vm/can_vm_suite.sh
// (not registered with ctest: this host's kernel has no AF_CAN). Runs as root in the VM: it
// takes vcan0 down and up with `ip link`.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "can_test_poses.hpp"
#include "edgepose/hal/socketcan/can_pose_sink.hpp"
#include "edgepose/hal/socketcan/socket_can_bus.hpp"

namespace edgepose::hal::socketcan {
namespace {

using core::Errc;

constexpr std::int64_t kSecond = 1'000'000'000;

SocketCanBus::Config vcan(bool own = false, std::uint32_t errors = kErrAllClasses) { return {"vcan0", own, errors}; }

void start(SocketCanBus& bus) {
  auto r = bus.configure().and_then([&] { return bus.start(); });
  ASSERT_TRUE(r) << r.error().message();
}

/// Writes one raw frame (error frames included) with a plain CAN_RAW socket, as a controller
/// driver would report them (Documentation/networking/can.rst, "Network Problem Notifications").
void inject(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = static_cast<int>(if_nametoindex("vcan0"));
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::memcpy(f.data, bytes.begin(), bytes.size());
  ASSERT_EQ(::write(fd, &f, sizeof f), static_cast<ssize_t>(sizeof f)) << std::strerror(errno);
  ::close(fd);
}

void link(const char* updown) {
  const std::string cmd = std::string("ip link set vcan0 ") + updown;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(SocketCanBusOnVcan, FramesPassBetweenTwoSocketsIntact) {
  SocketCanBus a(vcan()), b(vcan());
  start(a);
  start(b);
  const CanFrame sent{0x18DAF110, true, false, 5, {9, 8, 7, 6, 5}, 0};
  ASSERT_TRUE(a.send(sent, kSecond));
  auto got = b.receive(kSecond);
  ASSERT_TRUE(got) << got.error().message();
  EXPECT_EQ(got->id, sent.id);
  EXPECT_TRUE(got->extended);
  EXPECT_EQ(got->dlc, 5);
  EXPECT_EQ(got->data, sent.data);
  EXPECT_GT(got->t_host_ns, 0);
  const CanFrame rtr{0x123, false, true, 0, {}, 0};
  ASSERT_TRUE(a.send(rtr, kSecond));
  got = b.receive(kSecond);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->remote);
  EXPECT_EQ(got->id, 0x123U);
}

TEST(SocketCanBusOnVcan, OwnFramesComeBackOnlyWhenAsked) {
  SocketCanBus own(vcan(true)), plain(vcan(false));
  start(own);
  start(plain);
  ASSERT_TRUE(own.send({0x100, false, false, 1, {1}, 0}, kSecond));
  auto back = own.receive(kSecond);
  ASSERT_TRUE(back) << "CAN_RAW_RECV_OWN_MSGS: " << back.error().message();
  EXPECT_EQ(back->id, 0x100U);
  ASSERT_TRUE(plain.receive(kSecond)) << "the other socket sees it through the local loopback";
  ASSERT_TRUE(plain.send({0x200, false, false, 1, {2}, 0}, kSecond));
  auto at_own = own.receive(kSecond);
  ASSERT_TRUE(at_own);
  EXPECT_EQ(at_own->id, 0x200U);
  EXPECT_EQ(plain.receive(50'000'000).error().code, Errc::timeout) << "its own frame is not returned";
}

TEST(SocketCanBusOnVcan, ErrorFramesAreFilteredCountedAndBusOffBlocksSendsUntilRestart) {
  SocketCanBus bus(vcan()), deaf(vcan(false, 0));
  start(bus);
  start(deaf);
  inject(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_PASSIVE, 0, 0, 0, 0, 0, 0});
  inject(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0});
  auto r = bus.receive(kSecond);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::disconnected) << r.error().message();
  EXPECT_EQ(bus.stats().error_frames, 2U);
  EXPECT_EQ(bus.stats().bus_off, 1U);
  EXPECT_EQ(bus.error_counters().error_passive, 1U);
  EXPECT_EQ(bus.send({0x100, false, false, 0, {}, 0}, kSecond).error().code, Errc::disconnected) << "bus-off: fail fast";
  inject(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(bus.receive(100'000'000).error().code, Errc::timeout) << "a restart is counted, not delivered";
  EXPECT_EQ(bus.error_counters().restarts, 1U);
  EXPECT_TRUE(bus.send({0x100, false, false, 0, {}, 0}, kSecond)) << "sends work again after the restart";
  // The socket without an error filter never saw them.
  auto d = deaf.receive(100'000'000);
  ASSERT_TRUE(d) << "only the data frame: " << d.error().message();
  EXPECT_EQ(d->id, 0x100U);
  EXPECT_EQ(deaf.stats().error_frames, 0U);
}

TEST(SocketCanBusOnVcan, InterfaceDownIsDisconnectedAndStartReconnects) {
  SocketCanBus bus(vcan());
  start(bus);
  link("down");
  auto s = bus.send({0x100, false, false, 0, {}, 0}, kSecond);
  auto r = bus.receive(100'000'000);
  ASSERT_TRUE(bus.stop());
  auto again = bus.start();
  link("up");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, Errc::disconnected) << s.error().message();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::disconnected) << r.error().message();
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, Errc::disconnected) << again.error().message();
  ASSERT_TRUE(bus.start()) << "interface back up";
  EXPECT_EQ(bus.reconnects(), 1U);
  EXPECT_TRUE(bus.send({0x100, false, false, 0, {}, 0}, kSecond));
}

TEST(SocketCanBusOnVcan, AMissingInterfaceIsNotFoundAndABadNameIsInvalidConfig) {
  SocketCanBus missing({"vcan9", false, kErrAllClasses});
  ASSERT_TRUE(missing.configure());
  auto r = missing.start();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::not_found) << r.error().message();
  SocketCanBus too_long({"a-name-longer-than-15", false, kErrAllClasses});
  EXPECT_EQ(too_long.configure().error().code, Errc::invalid_config);
}

// The poses candump records; the host decodes the capture with docs/edgepose.dbc.
TEST(CanPoseSinkOnVcan, PublishesThePosesForCandump) {
  SocketCanBus bus(vcan());
  start(bus);
  CanPoseSink::Config c;
  c.layout.node_id = test::kCanVmNodeId;
  CanPoseSink sink(bus, c);
  ASSERT_TRUE(sink.configure() && sink.start());
  for (int i = 0; i < test::kCanVmPoseCount; ++i) {
    auto r = sink.publish(test::can_vm_pose(i));
    ASSERT_TRUE(r) << r.error().message();
  }
  ASSERT_TRUE(sink.stop());
  EXPECT_EQ(sink.stats().published, static_cast<std::uint64_t>(test::kCanVmPoseCount));
  EXPECT_EQ(sink.can_stats().heartbeats_sent, 2U) << "boot-up and stopped";
}

}  // namespace
}  // namespace edgepose::hal::socketcan
