// SPDX-License-Identifier: Apache-2.0
// CanBus contract against the mock and the candump-log replay.
#include <gtest/gtest.h>

#include <functional>

#include "edgepose/hal/mock/mock_can_bus.hpp"
#include "edgepose/hal/replay/candump_can_bus.hpp"
#include "test_files.hpp"

namespace edgepose::contract {
namespace {

using core::Errc;
using hal::CanBus;
using hal::CanFrame;

// Both backends are built to receive these three frames, then end.
const std::vector<CanFrame>& expected_rx() {
  static const std::vector<CanFrame> frames = {
      {0x123, false, false, 4, {0xDE, 0xAD, 0xBE, 0xEF}, 0},
      {0x18FF0001, true, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}, 0},
      {0x7FF, false, false, 0, {}, 0},
  };
  return frames;
}

struct BusCase {
  std::string name;
  std::function<std::unique_ptr<CanBus>()> make;
  friend void PrintTo(const BusCase& c, std::ostream* os) { *os << c.name; }
};

class CanBusContract : public ::testing::TestWithParam<BusCase> {};

TEST_P(CanBusContract, CallsNeedStart) {
  auto bus = GetParam().make();
  EXPECT_EQ(bus->send(expected_rx()[0], 0).error().code, Errc::invalid_state);
  EXPECT_EQ(bus->receive(0).error().code, Errc::invalid_state);
}

TEST_P(CanBusContract, ReceivesTheScriptedFramesThenEnds) {
  auto bus = GetParam().make();
  ASSERT_TRUE(bus->configure() && bus->start());
  for (const CanFrame& want : expected_rx()) {
    auto got = bus->receive(1'000'000);
    ASSERT_TRUE(got) << got.error().message();
    EXPECT_EQ(got->id, want.id);
    EXPECT_EQ(got->extended, want.extended);
    ASSERT_EQ(got->dlc, want.dlc);
    for (int i = 0; i < want.dlc; ++i) EXPECT_EQ(got->data[i], want.data[i]);
    EXPECT_GT(got->t_host_ns, 0);
  }
  EXPECT_EQ(bus->receive(0).error().code, Errc::end_of_stream);
  EXPECT_EQ(bus->stats().rx, 3U);
}

TEST_P(CanBusContract, SendsValidFramesAndRejectsInvalidOnes) {
  auto bus = GetParam().make();
  ASSERT_TRUE(bus->configure() && bus->start());
  EXPECT_TRUE(bus->send(expected_rx()[1], 1'000'000));
  CanFrame too_long = expected_rx()[0];
  too_long.dlc = 9;
  EXPECT_EQ(bus->send(too_long, 0).error().code, Errc::invalid_argument);
  CanFrame bad_id = expected_rx()[0];
  bad_id.id = 0x800;  // 12 bits on a standard frame
  EXPECT_EQ(bus->send(bad_id, 0).error().code, Errc::invalid_argument);
  EXPECT_EQ(bus->stats().tx, 1U);
  EXPECT_TRUE(bus->stop());
}

std::string candump_log() {
  static const std::string path = [] {
    const std::string p = test::scratch_dir("candump") + "/rx.log";
    test::write_bytes(p,
                      "(1436509052.249713) vcan0 123#DEADBEEF\n"
                      "(1436509052.250000) vcan0 20000080#0000000000000000\n"  // error frame: counted, skipped
                      "(1436509052.449847) vcan0 18FF0001#0102030405060708\n"
                      "(1436509052.650000) vcan0 7FF#\n");
    return p;
  }();
  return path;
}

INSTANTIATE_TEST_SUITE_P(
    Backends, CanBusContract,
    ::testing::Values(BusCase{"mock",
                              [] {
                                hal::mock::MockCanBus::Config c;
                                for (const CanFrame& f : expected_rx()) c.rx_script.push_back({hal::mock::MockCanBus::RxStep::Kind::frame, f});
                                return std::make_unique<hal::mock::MockCanBus>(std::move(c));
                              }},
                      BusCase{"candump",
                              [] {
                                return std::make_unique<hal::replay::CandumpCanBus>(
                                    hal::replay::CandumpCanBus::Config{candump_log(), test::scratch_dir("candump-tx") + "/tx.log", "replay0"});
                              }}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(CandumpCanBus, WritesSentFramesAsALogItCanReadBack) {
  const std::string tx = test::scratch_dir("candump-roundtrip") + "/tx.log";
  {
    hal::replay::CandumpCanBus writer({"", tx, "vcan0"});
    ASSERT_TRUE(writer.configure() && writer.start());
    for (const CanFrame& f : expected_rx()) ASSERT_TRUE(writer.send(f, 0));
    ASSERT_TRUE(writer.stop());
  }
  hal::replay::CandumpCanBus reader({tx, "", "vcan0"});
  ASSERT_TRUE(reader.configure() && reader.start());
  for (const CanFrame& want : expected_rx()) {
    auto got = reader.receive(0);
    ASSERT_TRUE(got);
    EXPECT_EQ(got->id, want.id);
    EXPECT_EQ(got->dlc, want.dlc);
    EXPECT_EQ(got->data, want.data);
  }
}

TEST(CandumpCanBus, ErrorFramesAreCountedNotDelivered) {
  hal::replay::CandumpCanBus bus({candump_log(), "", "vcan0"});
  ASSERT_TRUE(bus.configure() && bus.start());
  while (bus.receive(0)) {
  }
  EXPECT_EQ(bus.stats().error_frames, 1U);
}

TEST(CandumpCanBus, AMalformedLineFailsConfigureWithFileAndLine) {
  const std::string p = test::scratch_dir("candump-bad") + "/bad.log";
  test::write_bytes(p, "(1.0) vcan0 123#DEAD\n(2.0) vcan0 12G#00\n");
  hal::replay::CandumpCanBus bus({p, "", "vcan0"});
  auto r = bus.configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::corrupt_data);
  EXPECT_NE(r.error().message().find("bad.log:2"), std::string_view::npos) << r.error().message();
}

TEST(MockCanBus, BusOffFailsSendsUntilCleared) {
  hal::mock::MockCanBus bus({});
  ASSERT_TRUE(bus.configure() && bus.start());
  bus.set_bus_off(true);
  EXPECT_EQ(bus.send(expected_rx()[0], 0).error().code, Errc::disconnected);
  bus.set_bus_off(false);
  EXPECT_TRUE(bus.send(expected_rx()[0], 0));
  EXPECT_EQ(bus.stats().tx_errors, 1U);
  ASSERT_EQ(bus.sent().size(), 1U);
}

}  // namespace
}  // namespace edgepose::contract
