// SPDX-License-Identifier: Apache-2.0
// VelodyneDecoder: exact xyz and firing times on hand-built packets, dual returns, malformed
// packets, and every data packet of the real VLP-16 capture.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "edgepose/hal/lidar/velodyne_decoder.hpp"
#include "lidar_test_packets.hpp"
#include "test_files.hpp"

namespace edgepose::test::lidar {
namespace {

using hal::lidar::DualReturn;
using hal::lidar::LidarReturn;
using hal::lidar::VelodyneDecoder;
using hal::lidar::VelodyneModel;

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<LidarReturn> scratch() { return std::vector<LidarReturn>(384); }

TEST(LidarVelodyneDecoder, Vlp16PointsHaveTheManualsGeometryAndFiringTimes) {
  const VelodyneDecoder decoder({VelodyneModel::vlp16, DualReturn::strongest});
  const Bytes packet = velodyne_packet(9000, 40, 5000, 77, 1000);  // 90 deg, 0.4 deg per block, 10 m
  auto out = scratch();
  auto info = decoder.decode(packet, out);
  ASSERT_TRUE(info) << info.error().message();
  ASSERT_EQ(info->returns, 384U);
  EXPECT_EQ(info->t_first_ns, 1'000'000);
  EXPECT_EQ(info->t_next_ns, 1'000'000 + 12 * 110'592);

  const LidarReturn& a = out[0];  // block 0, laser 0 (-15 deg), first firing sequence
  EXPECT_NEAR(a.x_m, 10.0 * std::cos(-15 * kDeg), 1e-5);
  EXPECT_NEAR(a.y_m, 0.0, 1e-5);
  EXPECT_NEAR(a.z_m, 10.0 * std::sin(-15 * kDeg), 1e-5);
  EXPECT_EQ(a.t_ns, 1'000'000);
  EXPECT_EQ(a.ring, 0);
  EXPECT_EQ(a.intensity, 77.0f);

  const LidarReturn& b = out[17];  // block 0, channel 17: laser 1 (+1 deg) of the second sequence
  EXPECT_EQ(b.t_ns, 1'000'000 + 55'296 + 2'304);
  const double az_b = (90.0 + 0.4 * (55.296 + 2.304) / 110.592) * kDeg;  // precision azimuth, manual 9.5
  EXPECT_NEAR(b.azimuth_rad, az_b, 1e-6);
  EXPECT_NEAR(b.x_m, 10.0 * std::cos(1 * kDeg) * std::sin(az_b), 1e-5);
  EXPECT_NEAR(b.y_m, 10.0 * std::cos(1 * kDeg) * std::cos(az_b), 1e-5);
  EXPECT_EQ(b.ring, 1);

  const LidarReturn& c = out[3 * 32 + 5];  // block 3, laser 5
  EXPECT_EQ(c.t_ns, 1'000'000 + 3 * 110'592 + 5 * 2'304);
  const LidarReturn& last = out[383];  // block 11 interpolates with the gap before it
  EXPECT_NEAR(last.azimuth_rad, (90.0 + 11 * 0.4 + 0.4 * (55.296 + 15 * 2.304) / 110.592) * kDeg, 1e-6);
}

TEST(LidarVelodyneDecoder, Hdl32eFiresOneSequenceOf32LasersPerBlock) {
  const VelodyneDecoder decoder({VelodyneModel::hdl32e, DualReturn::strongest});
  const Bytes packet = velodyne_packet(0, 16, 2500, 1, 2000, 0x37, 0x21);
  auto out = scratch();
  auto info = decoder.decode(packet, out);
  ASSERT_TRUE(info);
  ASSERT_EQ(info->returns, 384U);
  EXPECT_EQ(info->t_next_ns, 2'000'000 + 12 * 46'080);
  const LidarReturn& p = out[2 * 32 + 31];
  EXPECT_EQ(p.t_ns, 2'000'000 + 2 * 46'080 + 31 * 1'152);
  EXPECT_EQ(p.ring, 31);
  EXPECT_NEAR(p.z_m, 5.0 * std::sin(10.67 * kDeg), 1e-5);
  EXPECT_DOUBLE_EQ(decoder.vertical_angle_deg(0), -30.67);
}

TEST(LidarVelodyneDecoder, DualReturnKeepsStrongestOrLastAndCountsTheOther) {
  Bytes packet = velodyne_packet(100, 0, 1000, 10, 0, 0x39);  // blocks pair up: same azimuth
  for (std::size_t b = 1; b < 12; b += 2) {
    for (std::size_t c = 0; c < 32; ++c) set_velodyne_channel(packet, b, c, 800, 200);  // strongest: nearer, brighter
  }
  set_velodyne_channel(packet, 1, 3, 0, 0);  // one pair with a single return
  auto out = scratch();
  const VelodyneDecoder strongest({VelodyneModel::vlp16, DualReturn::strongest});
  auto s = strongest.decode(packet, out);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->returns, 192U);
  EXPECT_EQ(s->discarded_returns, 191U);
  EXPECT_NEAR(std::hypot(out[0].x_m, out[0].y_m, out[0].z_m), 1.6, 1e-5);
  EXPECT_NEAR(std::hypot(out[3].x_m, out[3].y_m, out[3].z_m), 2.0, 1e-5) << "the only return of the pair";
  EXPECT_EQ(out[32].t_ns, 110'592) << "the second pair fires one block period later";
  EXPECT_EQ(s->t_next_ns, 6 * 110'592);

  const VelodyneDecoder last({VelodyneModel::vlp16, DualReturn::last});
  auto l = last.decode(packet, out);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->returns, 192U);
  EXPECT_EQ(l->discarded_returns, 191U);
  EXPECT_NEAR(std::hypot(out[0].x_m, out[0].y_m, out[0].z_m), 2.0, 1e-5);
}

TEST(LidarVelodyneDecoder, ZeroRangeIsSkippedAndCounted) {
  Bytes packet = velodyne_packet(0, 40, 1000, 1, 0);
  set_velodyne_channel(packet, 0, 0, 0, 0);
  set_velodyne_channel(packet, 5, 7, 0, 0);
  auto out = scratch();
  auto info = VelodyneDecoder({}).decode(packet, out);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->returns, 382U);
  EXPECT_EQ(info->empty_returns, 2U);
  EXPECT_EQ(out[0].ring, 1) << "the first stored return is laser 1";
}

TEST(LidarVelodyneDecoder, MalformedPacketsAreRejectedWithTheirReason) {
  const VelodyneDecoder decoder({});
  auto out = scratch();
  const Bytes good = velodyne_packet(0, 40, 1000, 1, 0);
  Bytes shorter(good.begin(), good.end() - 1);
  EXPECT_EQ(decoder.decode(shorter, out).error().code, core::Errc::truncated);
  Bytes longer = good;
  longer.push_back(std::byte{0});
  EXPECT_EQ(decoder.decode(longer, out).error().code, core::Errc::truncated);
  Bytes flag = good;
  flag[700] = std::byte{0};  // block 7's flag
  auto f = decoder.decode(flag, out);
  EXPECT_EQ(f.error().code, core::Errc::corrupt_data);
  EXPECT_NE(f.error().message().find("block 7"), std::string_view::npos);
  Bytes azimuth = good;
  azimuth[302] = std::byte{0xA0};  // block 3 azimuth 36000 = 0x8CA0
  azimuth[303] = std::byte{0x8C};
  EXPECT_EQ(decoder.decode(azimuth, out).error().code, core::Errc::corrupt_data);
  Bytes mode = good;
  mode[1204] = std::byte{0x40};
  EXPECT_EQ(decoder.decode(mode, out).error().code, core::Errc::corrupt_data);
  std::vector<LidarReturn> small(10);
  EXPECT_EQ(decoder.decode(good, small).error().code, core::Errc::invalid_argument);
  // An Ouster payload sent to the Velodyne port: wrong size.
  EXPECT_EQ(decoder.decode(Bytes(6464), out).error().code, core::Errc::truncated);
}

TEST(LidarVelodyneDecoder, EveryPacketOfTheRealVlp16CaptureDecodes) {
  const auto packets = udp_payloads(shared_data("lidar_pcap/velodyne_vlp16.pcap"), 2368);
  ASSERT_EQ(packets.size(), 84U);
  EXPECT_EQ(static_cast<unsigned>(packets[0][1205]), 0x21U) << "this VLP-16 reports the HDL-32E product id";
  const VelodyneDecoder decoder({VelodyneModel::vlp16, DualReturn::strongest});
  auto out = scratch();
  std::size_t returns = 0;
  std::size_t empty = 0;
  std::int64_t previous_next = -1;
  float previous_az = -1;
  int wraps = 0;
  for (const Bytes& p : packets) {
    auto info = decoder.decode(p, out);
    ASSERT_TRUE(info) << info.error().message();
    returns += info->returns;
    empty += info->empty_returns;
    EXPECT_EQ(info->returns + info->empty_returns, 384U);
    if (previous_next >= 0) {
      EXPECT_NEAR(static_cast<double>(info->t_first_ns - previous_next), 0.0, 1000.0) << "no packet lost";
    }
    previous_next = info->t_next_ns;
    for (std::size_t i = 0; i < info->returns; ++i) {
      const float r = std::hypot(out[i].x_m, out[i].y_m, out[i].z_m);
      ASSERT_GT(r, 0.3f);
      ASSERT_LT(r, 131.0f);  // 65535 x 2 mm
      ASSERT_LT(out[i].ring, 16);
      if (previous_az >= 0 && out[i].azimuth_rad < previous_az - 1.0f) ++wraps;
      if (previous_az >= 0 && out[i].azimuth_rad >= previous_az - 1.0f) {
        ASSERT_LT(out[i].azimuth_rad - previous_az, 0.01f) << "azimuth advances smoothly";
      }
      previous_az = out[i].azimuth_rad;
    }
  }
  EXPECT_EQ(wraps, 1) << "~1.1 revolutions: the azimuth wraps once";
  EXPECT_EQ(returns + empty, 84U * 384U);
  EXPECT_EQ(returns, 19579U) << "a third of the firings see nothing (sky)";
  std::printf("VLP-16 capture: %zu returns, %zu empty\n", returns, empty);
}

}  // namespace
}  // namespace edgepose::test::lidar
