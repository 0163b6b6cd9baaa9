// SPDX-License-Identifier: Apache-2.0
// The cell handshake on the mock register bank with a mock clock: what a PLC would read after
// each step of trigger -> busy -> result ready -> ack -> cleared, and the liveness rules.
#include "modbus_cell_sink.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "edgepose/core/time.hpp"
#include "edgepose/hal/mock/mock_clock.hpp"
#include "edgepose/hal/mock/mock_modbus_link.hpp"

namespace edgepose::tools {
namespace {

namespace reg = codec::reg;
using codec::CellStatus;
constexpr std::int64_t kMs = core::kNsPerMs;

template <typename Edit>
ModbusCellConfig with(Edit edit) {
  ModbusCellConfig c;
  edit(c);
  return c;
}

class ModbusCellSinkTest : public ::testing::Test {
 protected:
  void make(ModbusCellConfig config) {
    config_ = config;
    auto link = std::make_unique<hal::mock::MockModbusLink>(hal::mock::MockModbusLink::Config{256});
    link_ = link.get();
    sink_ = std::make_unique<ModbusCellSink>(std::move(link), config, clock_);
    ASSERT_TRUE(sink_->configure());
    ASSERT_TRUE(sink_->start());
  }
  // What the PLC sees.
  std::vector<std::uint16_t> map() {
    std::vector<std::uint16_t> m(codec::register_count(config_.map));
    EXPECT_TRUE(link_->peer_read(config_.map.base_address, m));
    return m;
  }
  codec::CellOutput read() { return codec::decode_output(map(), config_.map); }
  void plc_write(std::uint16_t offset, std::uint16_t value) {
    const std::array<std::uint16_t, 1> v = {value};
    ASSERT_TRUE(link_->peer_write(static_cast<std::uint16_t>(config_.map.base_address + offset), v));
  }
  // The cell reads its command block at most every 5 ms: step past that, as the service thread would.
  void service() {
    clock_.advance_ns(5 * kMs);
    ASSERT_TRUE(sink_->service(0));
  }
  core::PoseMsg pose(core::PoseStatus status = core::PoseStatus::ok, std::int64_t latency_ns = 1 * kMs) {
    core::PoseMsg p;
    p.status = status;
    p.T_parent_child.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
    p.quality = 0.5f;
    p.latency_ns = latency_ns;
    p.t_capture_ns = clock_.now_ns() - latency_ns;
    return p;
  }
  bool has(std::uint16_t bit) { return (read().state & bit) != 0; }

  hal::mock::MockClock clock_{1'000'000 * kMs};
  ModbusCellConfig config_;
  hal::mock::MockModbusLink* link_ = nullptr;
  std::unique_ptr<ModbusCellSink> sink_;
};

TEST_F(ModbusCellSinkTest, ContinuousResultIsReadableAndAckClearsResultReady) {
  make({});
  EXPECT_EQ(read().status, CellStatus::no_result);
  EXPECT_TRUE(has(reg::kStReady | reg::kStContinuous));
  EXPECT_FALSE(has(reg::kStPoseValid));

  ASSERT_TRUE(sink_->publish(pose()));
  codec::CellOutput out = read();
  EXPECT_EQ(out.status, CellStatus::ok);
  EXPECT_EQ(out.sequence, 1u);
  EXPECT_EQ(out.object_count, 1);
  EXPECT_NEAR(out.pose.values[0], 100.0, 1e-3);  // default encoding: mm
  EXPECT_NEAR(out.quality, 0.5f, 1e-4);
  EXPECT_EQ(out.latency_us, 1000u);
  EXPECT_TRUE(has(reg::kStPoseValid));
  EXPECT_TRUE(has(reg::kStResultReady));

  service();  // first command read sets the edge reference
  plc_write(reg::kControl, reg::kCtlResultAck);
  service();
  EXPECT_FALSE(has(reg::kStResultReady));
  EXPECT_TRUE(has(reg::kStPoseValid));  // the data stays valid until it ages
  ASSERT_TRUE(sink_->publish(pose()));
  EXPECT_TRUE(has(reg::kStResultReady));
  EXPECT_EQ(read().sequence, 2u);
}

TEST_F(ModbusCellSinkTest, StalePoseIsWithdrawnByTheWatchdog) {
  make(with([](ModbusCellConfig& c) { c.max_pose_age_ms = 200; }));
  ASSERT_TRUE(sink_->publish(pose()));
  clock_.advance_ns(150 * kMs);
  service();
  EXPECT_TRUE(has(reg::kStPoseValid));
  clock_.advance_ns(100 * kMs);
  service();
  const auto m = map();
  EXPECT_FALSE((m[reg::kState] & reg::kStPoseValid) != 0);
  EXPECT_EQ(m[reg::kStatus], static_cast<std::uint16_t>(CellStatus::no_data));
  for (std::size_t i = reg::kPose; i < m.size(); ++i) EXPECT_EQ(m[i], 0) << i;
}

TEST_F(ModbusCellSinkTest, LostAndFaultWithdrawThePose) {
  make({});
  ASSERT_TRUE(sink_->publish(pose()));
  ASSERT_TRUE(sink_->publish(pose(core::PoseStatus::lost)));
  EXPECT_EQ(read().status, CellStatus::no_data);
  EXPECT_FALSE(has(reg::kStPoseValid));
  EXPECT_EQ(read().sequence, 1u);  // a status-only message is not a new result
  ASSERT_TRUE(sink_->publish(pose(core::PoseStatus::fault)));
  EXPECT_EQ(read().status, CellStatus::fault);
  EXPECT_TRUE(has(reg::kStFault));
  EXPECT_FALSE(has(reg::kStReady));
}

TEST_F(ModbusCellSinkTest, TriggeredHandshakeAnswersWithTheTriggerId) {
  make(with([](ModbusCellConfig& c) { c.triggered = true; }));
  ASSERT_TRUE(sink_->publish(pose()));  // no trigger yet: nothing shown
  EXPECT_EQ(read().status, CellStatus::no_result);
  EXPECT_FALSE(has(reg::kStResultReady));
  service();

  plc_write(reg::kTriggerId, 42);
  plc_write(reg::kControl, reg::kCtlTrigger);
  clock_.advance_ns(5 * kMs);
  service();
  EXPECT_TRUE(has(reg::kStBusy));
  EXPECT_TRUE(has(reg::kStTriggerAck));
  EXPECT_EQ(read().health.triggers, 1u);

  // An estimate from input acquired before the trigger is not the answer.
  clock_.advance_ns(1 * kMs);
  ASSERT_TRUE(sink_->publish(pose(core::PoseStatus::ok, 10 * kMs)));
  EXPECT_TRUE(has(reg::kStBusy));
  EXPECT_FALSE(has(reg::kStResultReady));

  clock_.advance_ns(20 * kMs);
  ASSERT_TRUE(sink_->publish(pose(core::PoseStatus::ok, 5 * kMs)));
  codec::CellOutput out = read();
  EXPECT_EQ(out.acquisition_id, 42);
  EXPECT_EQ(out.status, CellStatus::ok);
  EXPECT_FALSE((out.state & reg::kStBusy) != 0);
  EXPECT_TRUE((out.state & reg::kStResultReady) != 0);
  EXPECT_TRUE((out.state & reg::kStPoseValid) != 0);

  // Later estimates do not overwrite the answer.
  clock_.advance_ns(1 * kMs);
  auto moved = pose();
  moved.T_parent_child.translation().x() = 9.0;
  ASSERT_TRUE(sink_->publish(moved));
  EXPECT_NEAR(read().pose.values[0], 100.0, 1e-3);

  plc_write(reg::kControl, reg::kCtlTrigger | reg::kCtlResultAck);
  service();
  EXPECT_FALSE(has(reg::kStResultReady));
  EXPECT_TRUE(has(reg::kStTriggerAck));
  plc_write(reg::kControl, 0);
  service();
  EXPECT_FALSE(has(reg::kStTriggerAck));
}

TEST_F(ModbusCellSinkTest, TriggerWithoutFreshInputTimesOut) {
  make(with([](ModbusCellConfig& c) { c.triggered = true; c.trigger_timeout_ms = 100; }));
  service();
  plc_write(reg::kTriggerId, 7);
  plc_write(reg::kControl, reg::kCtlTrigger);
  service();
  ASSERT_TRUE(sink_->publish(pose(core::PoseStatus::lost)));  // lost is not an answer
  EXPECT_TRUE(has(reg::kStBusy));
  clock_.advance_ns(101 * kMs);
  service();
  const codec::CellOutput out = read();
  EXPECT_EQ(out.status, CellStatus::timeout);
  EXPECT_EQ(out.acquisition_id, 7);
  EXPECT_EQ(out.health.trigger_timeouts, 1u);
  EXPECT_TRUE((out.state & reg::kStResultReady) != 0);
  EXPECT_FALSE((out.state & (reg::kStBusy | reg::kStPoseValid)) != 0);
}

TEST_F(ModbusCellSinkTest, OneRequestAtATimeAndNoEdgeFromAStaleTrigger) {
  make(with([](ModbusCellConfig& c) { c.triggered = true; }));
  plc_write(reg::kControl, reg::kCtlTrigger);  // left high by a previous session
  service();
  EXPECT_FALSE(has(reg::kStBusy));
  plc_write(reg::kControl, 0);
  service();
  plc_write(reg::kControl, reg::kCtlTrigger);
  service();
  EXPECT_TRUE(has(reg::kStBusy));
  plc_write(reg::kControl, 0);
  service();
  plc_write(reg::kControl, reg::kCtlTrigger);  // second trigger while busy: ignored
  service();
  EXPECT_EQ(read().health.triggers, 1u);
}

TEST_F(ModbusCellSinkTest, ClearWithdrawsTheResult) {
  make({});
  ASSERT_TRUE(sink_->publish(pose()));
  service();
  plc_write(reg::kControl, reg::kCtlClear);
  service();
  const auto m = map();
  EXPECT_EQ(m[reg::kStatus], static_cast<std::uint16_t>(CellStatus::no_result));
  EXPECT_EQ(m[reg::kState] & (reg::kStPoseValid | reg::kStResultReady), 0);
  for (std::size_t i = reg::kPose; i < m.size(); ++i) EXPECT_EQ(m[i], 0) << i;
}

TEST_F(ModbusCellSinkTest, NextObjectPastTheLastSaysNoObject) {
  make({});
  ASSERT_TRUE(sink_->publish(pose()));
  service();
  plc_write(reg::kControl, reg::kCtlNextObject);
  service();
  EXPECT_EQ(read().status, CellStatus::no_object);
  EXPECT_FALSE(has(reg::kStPoseValid));
}

TEST_F(ModbusCellSinkTest, HeartbeatsBothWays) {
  make(with([](ModbusCellConfig& c) { c.peer_heartbeat_timeout_ms = 3000; }));
  service();
  const std::uint16_t hb0 = read().heartbeat_out;
  clock_.advance_ns(1001 * kMs);
  service();
  EXPECT_EQ(read().heartbeat_out, hb0 + 1);
  clock_.advance_ns(2100 * kMs);
  service();
  EXPECT_TRUE(has(reg::kStPeerLost));
  plc_write(reg::kHeartbeatIn, 1);
  service();
  EXPECT_FALSE(has(reg::kStPeerLost));
}

TEST_F(ModbusCellSinkTest, ValueOutsideTheIntegerFormatIsNotPublishedAsValid) {
  ModbusCellConfig config;
  config.map.format = codec::NumberFormat::int16;
  config.map.position_decimals = 2;  // 100 mm x 100 = 10000 fits; 400 mm does not
  make(config);
  ASSERT_TRUE(sink_->publish(pose()));
  EXPECT_EQ(read().status, CellStatus::ok);
  auto far = pose();
  far.T_parent_child.translation().x() = 0.4;
  ASSERT_TRUE(sink_->publish(far));
  EXPECT_EQ(read().status, CellStatus::out_of_range);
  EXPECT_FALSE(has(reg::kStPoseValid));
}

TEST_F(ModbusCellSinkTest, MapStartsAtTheBaseAddress) {
  ModbusCellConfig config;
  config.map.base_address = 100;
  make(config);
  std::array<std::uint16_t, 1> magic{};
  ASSERT_TRUE(link_->peer_read(100 + reg::kMagic, magic));
  EXPECT_EQ(magic[0], reg::kMagicValue);
  ASSERT_TRUE(link_->peer_read(reg::kMagic, magic));
  EXPECT_EQ(magic[0], 0);
}

TEST_F(ModbusCellSinkTest, LinkDownIsAnErrorAndCounted) {
  make({});
  link_->set_link_down(true);
  EXPECT_FALSE(sink_->publish(pose()));
  clock_.advance_ns(5 * kMs);
  EXPECT_FALSE(sink_->service(0));
  EXPECT_EQ(sink_->stats().failed, 1u);
  link_->set_link_down(false);
  EXPECT_TRUE(sink_->publish(pose()));
  EXPECT_EQ(sink_->stats().published, 1u);
}

TEST_F(ModbusCellSinkTest, StopDropsReadyAndValid) {
  make({});
  ASSERT_TRUE(sink_->publish(pose()));
  ASSERT_TRUE(sink_->stop());
  std::array<std::uint16_t, 1> state{};
  ASSERT_TRUE(link_->peer_read(reg::kState, state));
  EXPECT_EQ(state[0] & (reg::kStReady | reg::kStPoseValid), 0);
}

}  // namespace
}  // namespace edgepose::tools
