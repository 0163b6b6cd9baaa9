// SPDX-License-Identifier: Apache-2.0
// CanBus contract for live buses (UdpCanBus on loopback; SocketCanBus on vcan0 where the kernel
// has one, i.e. in the CAN VM): the same promises as can_bus_contract_test.cpp (calls need
// start, frames arrive intact, invalid frames are refused) with a peer bus as the other node
// instead of a script, and a live bus's end: timeout instead of end_of_stream.
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>

#include "edgepose/core/time.hpp"
#include "edgepose/hal/socketcan/udp_can_bus.hpp"
#if EDGEPOSE_HAVE_SOCKETCAN
#include "edgepose/hal/socketcan/socket_can_bus.hpp"
#endif

namespace edgepose::contract {
namespace {

using core::Errc;
using hal::CanBus;
using hal::CanFrame;
using hal::socketcan::UdpCanBus;

// The frames of the replay contract: standard, extended with 8 bytes, empty standard.
const std::vector<CanFrame>& frames() {
  static const std::vector<CanFrame> f = {
      {0x123, false, false, 4, {0xDE, 0xAD, 0xBE, 0xEF}, 0},
      {0x18FF0001, true, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}, 0},
      {0x7FF, false, false, 0, {}, 0},
  };
  return f;
}

/// A bus under test and a peer that reaches it, both started. Empty `skip` means ready.
struct BusPair {
  std::unique_ptr<CanBus> bus;
  std::unique_ptr<CanBus> peer;
  std::string skip;
};

struct LiveCase {
  std::string name;
  std::function<BusPair()> make;
  friend void PrintTo(const LiveCase& c, std::ostream* os) { *os << c.name; }
};

class LiveCanBusContract : public ::testing::TestWithParam<LiveCase> {
 protected:
  void SetUp() override {
    pair_ = GetParam().make();
    if (!pair_.skip.empty()) {
      // In the CAN VM (EDGEPOSE_REQUIRE_VCAN=1) a missing vcan0 is a failure, not a skip.
      if (std::getenv("EDGEPOSE_REQUIRE_VCAN") != nullptr) FAIL() << pair_.skip;
      GTEST_SKIP() << pair_.skip;
    }
  }
  BusPair pair_;
};

TEST_P(LiveCanBusContract, CallsNeedStart) {
  ASSERT_TRUE(pair_.bus->stop());
  EXPECT_EQ(pair_.bus->send(frames()[0], 0).error().code, Errc::invalid_state);
  EXPECT_EQ(pair_.bus->receive(0).error().code, Errc::invalid_state);
}

TEST_P(LiveCanBusContract, ReceivesWhatThePeerSentThenTimesOut) {
  for (const CanFrame& f : frames()) ASSERT_TRUE(pair_.peer->send(f, 100'000'000));
  for (const CanFrame& want : frames()) {
    auto got = pair_.bus->receive(1'000'000'000);
    ASSERT_TRUE(got) << got.error().message();
    EXPECT_EQ(got->id, want.id);
    EXPECT_EQ(got->extended, want.extended);
    EXPECT_FALSE(got->remote);
    ASSERT_EQ(got->dlc, want.dlc);
    for (int i = 0; i < want.dlc; ++i) EXPECT_EQ(got->data[static_cast<std::size_t>(i)], want.data[static_cast<std::size_t>(i)]);
    EXPECT_GT(got->t_host_ns, 0);
  }
  const std::int64_t t0 = core::monotonic_now_ns();
  EXPECT_EQ(pair_.bus->receive(20'000'000).error().code, Errc::timeout);
  EXPECT_GE(core::monotonic_now_ns() - t0, 19'000'000) << "waited for the deadline";
  EXPECT_EQ(pair_.bus->stats().rx, 3U);
  EXPECT_EQ(pair_.bus->stats().timeouts, 1U);
}

TEST_P(LiveCanBusContract, SendsValidFramesAndRejectsInvalidOnes) {
  EXPECT_TRUE(pair_.bus->send(frames()[1], 100'000'000));
  CanFrame too_long = frames()[0];
  too_long.dlc = 9;
  EXPECT_EQ(pair_.bus->send(too_long, 0).error().code, Errc::invalid_argument);
  CanFrame bad_id = frames()[0];
  bad_id.id = 0x800;
  EXPECT_EQ(pair_.bus->send(bad_id, 0).error().code, Errc::invalid_argument);
  EXPECT_EQ(pair_.bus->stats().tx, 1U);
  auto at_peer = pair_.peer->receive(1'000'000'000);
  ASSERT_TRUE(at_peer) << at_peer.error().message();
  EXPECT_EQ(at_peer->id, frames()[1].id);
  EXPECT_EQ(at_peer->data, frames()[1].data);
}

TEST_P(LiveCanBusContract, StopsAndStartsAgain) {
  ASSERT_TRUE(pair_.bus->stop());
  ASSERT_TRUE(pair_.bus->start());
  ASSERT_TRUE(pair_.peer->send(frames()[0], 100'000'000));
  auto got = pair_.bus->receive(1'000'000'000);
  ASSERT_TRUE(got) << got.error().message();
  EXPECT_EQ(got->id, frames()[0].id);
}

BusPair udp_pair() {
  BusPair p;
  auto bus = std::make_unique<UdpCanBus>(UdpCanBus::Config{});
  auto peer = std::make_unique<UdpCanBus>(UdpCanBus::Config{});
  if (!bus->configure() || !peer->configure()) return {nullptr, nullptr, "cannot bind UDP on 127.0.0.1"};
  // Each sends to the other's ephemeral port: configure again with the peer known.
  const std::uint16_t bus_port = bus->bound_port();
  const std::uint16_t peer_port = peer->bound_port();
  bus = std::make_unique<UdpCanBus>(UdpCanBus::Config{"127.0.0.1", bus_port, "127.0.0.1", peer_port});
  peer = std::make_unique<UdpCanBus>(UdpCanBus::Config{"127.0.0.1", peer_port, "127.0.0.1", bus_port});
  EXPECT_TRUE(bus->configure() && bus->start() && peer->configure() && peer->start());
  p.bus = std::move(bus);
  p.peer = std::move(peer);
  return p;
}

#if EDGEPOSE_HAVE_SOCKETCAN
BusPair vcan_pair() {
  using hal::socketcan::SocketCanBus;
  BusPair p;
  p.bus = std::make_unique<SocketCanBus>(SocketCanBus::Config{"vcan0", false, hal::socketcan::kErrAllClasses});
  p.peer = std::make_unique<SocketCanBus>(SocketCanBus::Config{"vcan0", false, hal::socketcan::kErrAllClasses});
  for (CanBus* b : {p.bus.get(), p.peer.get()}) {
    if (auto r = b->configure().and_then([&] { return b->start(); }); !r) {
      p.skip = std::string("SocketCAN vcan0 not available here (") + std::string(r.error().message()) +
               "): run tests/vm/run_in_can_vm.sh, or ctest -L integration";
      return p;
    }
  }
  return p;
}
#endif

std::vector<LiveCase> live_cases() {
  std::vector<LiveCase> cases{{"udp", udp_pair}};
#if EDGEPOSE_HAVE_SOCKETCAN
  cases.push_back({"socketcan_vcan0", vcan_pair});
#endif
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Backends, LiveCanBusContract, ::testing::ValuesIn(live_cases()),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace edgepose::contract
