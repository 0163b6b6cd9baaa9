// SPDX-License-Identifier: Apache-2.0
// SweepAssembler on hand-made returns: azimuth and frame cuts, the carried remainder, relative
// times across the Velodyne hour wrap, capacity, and packet gaps.
#include <gtest/gtest.h>

#include <numbers>

#include "edgepose/hal/lidar/sweep_assembler.hpp"

namespace edgepose::test::lidar {
namespace {

using hal::lidar::LidarReturn;
using hal::lidar::PacketInfo;
using hal::lidar::SweepAssembler;
using hal::lidar::SweepCut;

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;

LidarReturn at(float azimuth_deg, std::int64_t t_ns, std::uint16_t frame = 0, std::uint16_t ring = 0) {
  LidarReturn r;
  r.x_m = azimuth_deg;
  r.azimuth_rad = azimuth_deg * kDeg;
  r.t_ns = t_ns;
  r.frame_id = frame;
  r.ring = ring;
  return r;
}

PacketInfo span(std::int64_t first, std::int64_t next) {
  PacketInfo i;
  i.timed = true;
  i.t_first_ns = first;
  i.t_next_ns = next;
  return i;
}

SweepAssembler assembler(SweepCut cut, double cut_deg = 0, std::int64_t wrap = 0) {
  SweepAssembler a;
  EXPECT_TRUE(a.configure({cut, cut_deg, wrap, 8}));
  return a;
}

TEST(LidarSweepAssembler, CutsAtTheAzimuthWrapAndCarriesTheRest) {
  SweepAssembler a = assembler(SweepCut::azimuth);
  std::vector<core::Point> first(16), second(16);
  a.begin(first);
  const std::vector<LidarReturn> p1 = {at(340, 100), at(350, 200)};
  const std::vector<LidarReturn> p2 = {at(355, 300), at(359, 400), at(1, 500), at(5, 600)};
  EXPECT_FALSE(a.add(p1, span(100, 300)));
  ASSERT_TRUE(a.add(p2, span(300, 700)));
  EXPECT_EQ(a.carried(), 2U);
  const auto s1 = a.finish();
  EXPECT_EQ(s1.points, 4U);
  EXPECT_EQ(s1.t_sample_ns, 100);
  EXPECT_FLOAT_EQ(first[3].t_rel_s, 300e-9f);
  a.begin(second);
  EXPECT_EQ(a.carried(), 0U);
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(9, 700)}, span(700, 800)));
  const auto s2 = a.finish();
  EXPECT_EQ(s2.points, 3U);
  EXPECT_EQ(s2.t_sample_ns, 500);
  EXPECT_FLOAT_EQ(second[0].x_m, 1.0f);
  EXPECT_FLOAT_EQ(second[0].t_rel_s, 0.0f);
  EXPECT_FLOAT_EQ(second[2].t_rel_s, 200e-9f);
  EXPECT_EQ(a.packet_gaps(), 0U);
}

TEST(LidarSweepAssembler, ConfigurableCutAngleAndSmallStepsBackAreNoCut) {
  SweepAssembler a = assembler(SweepCut::azimuth, 180);
  std::vector<core::Point> out(16);
  a.begin(out);
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(350, 1), at(10, 2), at(9.5f, 3), at(170, 4)}, {}));
  EXPECT_TRUE(a.add(std::vector<LidarReturn>{at(179, 5), at(181, 6)}, {}));
  EXPECT_EQ(a.finish().points, 5U);
}

TEST(LidarSweepAssembler, FrameCutOnANewFrameId) {
  SweepAssembler a = assembler(SweepCut::frame_id);
  std::vector<core::Point> out(16);
  a.begin(out);
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(90, 1, 7, 3), at(0, 2, 7, 4)}, {}));
  EXPECT_TRUE(a.add(std::vector<LidarReturn>{at(270, 3, 7), at(180, 4, 8)}, {}));
  const auto s = a.finish();
  EXPECT_EQ(s.points, 3U);
  EXPECT_EQ(out[1].ring, 4);
}

TEST(LidarSweepAssembler, PointsBeyondTheBufferAreDroppedAndCounted) {
  SweepAssembler a = assembler(SweepCut::azimuth);
  std::vector<core::Point> out(3);
  a.begin(out);
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(1, 1), at(2, 2), at(3, 3), at(4, 4), at(5, 5)}, {}));
  const auto s = a.finish();
  EXPECT_EQ(s.points, 3U);
  EXPECT_EQ(s.points_dropped, 2U);
}

TEST(LidarSweepAssembler, TimeAcrossTheHourWrapStaysRelative) {
  constexpr std::int64_t kHour = 3600LL * 1'000'000'000;
  SweepAssembler a = assembler(SweepCut::azimuth, 0, kHour);
  std::vector<core::Point> out(8);
  a.begin(out);
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(10, kHour - 1000)}, span(kHour - 1000, kHour + 400)));
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(20, 400)}, span(400, 1800)));
  const auto s = a.finish();
  EXPECT_EQ(s.points, 2U);
  EXPECT_FLOAT_EQ(out[1].t_rel_s, 1400e-9f);
  EXPECT_EQ(a.packet_gaps(), 0U);
}

TEST(LidarSweepAssembler, GapsAreCountedAndTimeRunningBackwardsEndsTheSweep) {
  SweepAssembler a = assembler(SweepCut::azimuth);
  std::vector<core::Point> out(16);
  a.begin(out);
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(10, 1000)}, span(1000, 2000)));
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(30, 5000)}, span(5000, 6000)));  // two packets missing
  EXPECT_EQ(a.packet_gaps(), 1U);
  EXPECT_TRUE(a.add(std::vector<LidarReturn>{at(31, 10), at(32, 20)}, span(10, 1010)));  // replay restarted
  EXPECT_EQ(a.packet_gaps(), 2U);
  EXPECT_EQ(a.carried(), 2U);
  EXPECT_EQ(a.finish().points, 2U);
  a.begin(out);
  EXPECT_EQ(a.finish().t_sample_ns, 10);
}

TEST(LidarSweepAssembler, ResetForgetsTheStream) {
  SweepAssembler a = assembler(SweepCut::azimuth);
  std::vector<core::Point> out(16);
  a.begin(out);
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(350, 1000)}, span(1000, 2000)));
  a.reset();
  a.begin(out);
  EXPECT_TRUE(a.empty());
  EXPECT_FALSE(a.add(std::vector<LidarReturn>{at(10, 10)}, span(10, 1010))) << "no cut, no gap after a reset";
  EXPECT_EQ(a.packet_gaps(), 0U);
}

TEST(LidarSweepAssembler, ConfigureRejectsBadSettings) {
  SweepAssembler a;
  EXPECT_EQ(a.configure({SweepCut::azimuth, 360, 0, 8}).error().code, core::Errc::invalid_config);
  EXPECT_EQ(a.configure({SweepCut::azimuth, 0, 0, 0}).error().code, core::Errc::invalid_config);
}

}  // namespace
}  // namespace edgepose::test::lidar
