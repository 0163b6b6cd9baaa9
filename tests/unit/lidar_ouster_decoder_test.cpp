// SPDX-License-Identifier: Apache-2.0
// Ouster metadata and OusterDecoder: both real metadata files, the sensor model on hand-built
// LEGACY and RNG19 packets, malformed packets, and the two real captures.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "edgepose/hal/lidar/ouster_decoder.hpp"
#include "lidar_test_packets.hpp"
#include "test_files.hpp"

namespace edgepose::test::lidar {
namespace {

using hal::lidar::LidarReturn;
using hal::lidar::OusterDecoder;
using hal::lidar::OusterMetadata;
using hal::lidar::OusterProfile;

constexpr double kDeg = std::numbers::pi / 180.0;

std::unique_ptr<OusterDecoder> decoder_for(const OusterMetadata& m) {
  auto d = OusterDecoder::create(m);
  EXPECT_TRUE(d) << d.error().message();
  return std::move(*d);
}

TEST(LidarOusterMetadata, ReadsTheOs1_32Firmware2Metadata) {
  auto m = hal::lidar::load_ouster_metadata(shared_data("lidar_pcap/OS-1-32-G_v2.1.1_1024x10.json"));
  ASSERT_TRUE(m) << m.error().message();
  EXPECT_EQ(m->beam_altitude_deg.size(), 32U);
  EXPECT_DOUBLE_EQ(m->beam_altitude_deg[0], 12.75);
  EXPECT_DOUBLE_EQ(m->beam_azimuth_deg[31], 4.24);
  EXPECT_DOUBLE_EQ(m->lidar_origin_to_beam_origin_mm, 15.806);
  EXPECT_EQ(m->columns_per_packet, 16U);
  EXPECT_EQ(m->pixels_per_column, 32U);
  EXPECT_EQ(m->columns_per_frame, 1024U);
  EXPECT_EQ(m->frames_per_second, 10U);
  EXPECT_EQ(m->profile, OusterProfile::legacy);
  EXPECT_DOUBLE_EQ(m->lidar_to_sensor[0], -1.0);
  EXPECT_DOUBLE_EQ(m->lidar_to_sensor[11], 36.18);
}

TEST(LidarOusterMetadata, OldMetadataGetsTheDocumentedDefaults) {
  auto m = hal::lidar::load_ouster_metadata(shared_data("lidar_pcap/ouster_os1_64_legacy.json"));
  ASSERT_TRUE(m) << m.error().message();
  EXPECT_EQ(m->pixels_per_column, 64U);
  EXPECT_EQ(m->columns_per_packet, 16U);
  EXPECT_EQ(m->columns_per_frame, 1024U);
  EXPECT_DOUBLE_EQ(m->lidar_origin_to_beam_origin_mm, 12.163);
  EXPECT_DOUBLE_EQ(m->lidar_to_sensor[0], 1.0) << "no transform given: identity";
}

TEST(LidarOusterMetadata, NestedFirmware3LayoutAndTheRng19Profile) {
  auto m = hal::lidar::parse_ouster_metadata(R"({
    "beam_intrinsics": {"beam_altitude_angles": [1, -1], "beam_azimuth_angles": [0.5, -0.5],
                        "lidar_origin_to_beam_origin_mm": 27.67},
    "lidar_data_format": {"columns_per_packet": 16, "pixels_per_column": 2, "columns_per_frame": 2048},
    "config_params": {"lidar_mode": "2048x10", "udp_profile_lidar": "RNG19_RFL8_SIG16_NIR16"}})", "v3.json");
  ASSERT_TRUE(m) << m.error().message();
  EXPECT_EQ(m->profile, OusterProfile::rng19_rfl8_sig16_nir16);
  EXPECT_EQ(m->columns_per_frame, 2048U);
  EXPECT_DOUBLE_EQ(m->lidar_origin_to_beam_origin_mm, 27.67);
}

TEST(LidarOusterMetadata, BadMetadataNamesTheFieldAndFile) {
  const auto code_and_text = [](const char* json) {
    auto m = hal::lidar::parse_ouster_metadata(json, "m.json");
    EXPECT_FALSE(m);
    return std::pair{m.error().code, std::string(m.error().message())};
  };
  EXPECT_EQ(code_and_text("{not json").first, core::Errc::corrupt_data);
  auto missing = code_and_text(R"({"beam_azimuth_angles": [1], "lidar_mode": "1024x10"})");
  EXPECT_EQ(missing.first, core::Errc::invalid_config);
  EXPECT_NE(missing.second.find("m.json: beam_altitude_angles"), std::string::npos);
  auto lengths = code_and_text(R"({"beam_altitude_angles": [1, 2], "beam_azimuth_angles": [1], "lidar_mode": "1024x10"})");
  EXPECT_EQ(lengths.first, core::Errc::invalid_config);
  auto mode = code_and_text(R"({"beam_altitude_angles": [1], "beam_azimuth_angles": [1], "lidar_mode": "fast"})");
  EXPECT_NE(mode.second.find("lidar_mode"), std::string::npos);
  auto cpp = code_and_text(R"({"beam_altitude_angles": [1], "beam_azimuth_angles": [1], "lidar_mode": "1024x10", "columns_per_packet": -3})");
  EXPECT_NE(cpp.second.find("columns_per_packet"), std::string::npos);
  auto profile = code_and_text(
      R"({"beam_altitude_angles": [1], "beam_azimuth_angles": [1], "lidar_mode": "1024x10", "udp_profile_lidar": "RNG15_RFL8_NIR8"})");
  EXPECT_EQ(profile.first, core::Errc::unsupported);
  EXPECT_EQ(hal::lidar::load_ouster_metadata("/nonexistent/meta.json").error().code, core::Errc::not_found);
}

// The manual's "Lidar Range to XYZ" written out for one pixel.
void expect_sensor_model(const LidarReturn& p, const OusterMetadata& m, std::uint16_t id, std::size_t beam, double range_mm) {
  const double enc = 2 * std::numbers::pi * (1.0 - static_cast<double>(id) / m.columns_per_frame);
  const double az = -m.beam_azimuth_deg[beam] * kDeg;
  const double alt = m.beam_altitude_deg[beam] * kDeg;
  const double n = m.lidar_origin_to_beam_origin_mm;
  const double x = (range_mm - n) * std::cos(enc + az) * std::cos(alt) + n * std::cos(enc);
  const double y = (range_mm - n) * std::sin(enc + az) * std::cos(alt) + n * std::sin(enc);
  const double z = (range_mm - n) * std::sin(alt);
  const auto& T = m.lidar_to_sensor;
  EXPECT_NEAR(p.x_m, (T[0] * x + T[1] * y + T[2] * z + T[3]) / 1000, 1e-5);
  EXPECT_NEAR(p.y_m, (T[4] * x + T[5] * y + T[6] * z + T[7]) / 1000, 1e-5);
  EXPECT_NEAR(p.z_m, (T[8] * x + T[9] * y + T[10] * z + T[11]) / 1000, 1e-5);
  EXPECT_EQ(p.ring, beam);
}

class LidarOusterProfiles : public ::testing::TestWithParam<OusterProfile> {};

TEST_P(LidarOusterProfiles, PointsFollowTheSensorModelAndColumnTimes) {
  OusterMetadata m = small_ouster(3, GetParam());
  m.lidar_to_sensor = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1};
  auto decoder = decoder_for(m);
  const Bytes packet = ouster_packet(m, {{5'000'000, 4, 9, true, {10000, 0, 2500}, 30},
                                         {5'006'250, 5, 9, true, {1000, 2000, 3000}, 31},
                                         {5'012'500, 6, 9, false, {1000, 1000, 1000}, 0},
                                         {5'018'750, 7, 9, true, {0, 0, 4000}, 32}});
  ASSERT_EQ(packet.size(), decoder->packet_bytes());
  std::vector<LidarReturn> out(decoder->max_returns_per_packet());
  auto info = decoder->decode(packet, out);
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->returns, 6U);
  EXPECT_EQ(info->empty_returns, 3U);
  EXPECT_EQ(info->invalid_columns, 1U);
  EXPECT_EQ(info->t_first_ns, 5'000'000);
  EXPECT_EQ(info->t_next_ns, 5'018'750 + 6'250'000) << "16 columns at 10 Hz: 6.25 ms per column";
  expect_sensor_model(out[0], m, 4, 0, 10000);
  expect_sensor_model(out[1], m, 4, 2, 2500);
  expect_sensor_model(out[3], m, 5, 1, 2000);
  expect_sensor_model(out[5], m, 7, 2, 4000);
  EXPECT_EQ(out[0].t_ns, 5'000'000);
  EXPECT_EQ(out[2].t_ns, 5'006'250);
  EXPECT_EQ(out[5].t_ns, 5'018'750);
  EXPECT_EQ(out[0].frame_id, 9);
  EXPECT_EQ(out[0].intensity, 30.0f);
  EXPECT_NEAR(out[0].azimuth_rad, 2 * std::numbers::pi * (1 - 4.0 / 16), 1e-6);
}

TEST_P(LidarOusterProfiles, MalformedPacketsAreRejected) {
  const OusterMetadata m = small_ouster(3, GetParam());
  auto decoder = decoder_for(m);
  std::vector<LidarReturn> out(decoder->max_returns_per_packet());
  Bytes good = ouster_packet(m, {{1, 0, 0, true, {100, 100, 100}, 1}});
  EXPECT_TRUE(decoder->decode(good, out));
  Bytes shorter(good.begin(), good.end() - 4);
  EXPECT_EQ(decoder->decode(shorter, out).error().code, core::Errc::truncated);
  Bytes bad_id = ouster_packet(m, {{1, 16, 0, true, {100}, 1}});  // 16 columns per frame: ids 0..15
  auto e = decoder->decode(bad_id, out);
  EXPECT_EQ(e.error().code, core::Errc::corrupt_data);
  EXPECT_NE(e.error().message().find("measurement id 16"), std::string_view::npos);
  EXPECT_EQ(decoder->decode(velodyne_packet(0, 40, 1, 1, 0), out).error().code, core::Errc::truncated);
  Bytes bad_time = ouster_packet(m, {{std::uint64_t{1} << 63, 0, 0, true, {100}, 1}});  // found by the fuzzer: overflowed
  EXPECT_EQ(decoder->decode(bad_time, out).error().code, core::Errc::corrupt_data);
}

INSTANTIATE_TEST_SUITE_P(Both, LidarOusterProfiles,
                         ::testing::Values(OusterProfile::legacy, OusterProfile::rng19_rfl8_sig16_nir16));

TEST(LidarOusterDecoder, Rng19KeepsNineteenRangeBitsAndChecksThePacketType) {
  const OusterMetadata m = small_ouster(2, OusterProfile::rng19_rfl8_sig16_nir16);
  auto decoder = decoder_for(m);
  std::vector<LidarReturn> out(decoder->max_returns_per_packet());
  Bytes packet = ouster_packet(m, {{1, 0, 3, true, {(1U << 19) | 5000U, 0}, 1}});
  auto info = decoder->decode(packet, out);
  ASSERT_TRUE(info);
  ASSERT_EQ(info->returns, 1U);
  expect_sensor_model(out[0], m, 0, 0, 5000);
  packet[0] = std::byte{2};
  EXPECT_EQ(decoder->decode(packet, out).error().code, core::Errc::corrupt_data);
}

TEST(LidarOusterDecoder, CreateRefusesIncompleteIntrinsics) {
  OusterMetadata m = small_ouster(3, OusterProfile::legacy);
  m.pixels_per_column = 4;  // more pixels than beams
  EXPECT_EQ(OusterDecoder::create(m).error().code, core::Errc::invalid_config);
}

struct CaptureSummary {
  std::size_t packets = 0, returns = 0, empty = 0, gaps = 0, within_120m = 0;
  std::set<std::uint16_t> frames;
};

CaptureSummary decode_capture(const char* pcap, const char* json) {
  auto m = hal::lidar::load_ouster_metadata(shared_data(std::string("lidar_pcap/") + json));
  EXPECT_TRUE(m);
  auto decoder = decoder_for(*m);
  std::vector<LidarReturn> out(decoder->max_returns_per_packet());
  CaptureSummary s;
  std::int64_t previous_next = -1;
  float previous_az = 10;
  for (const Bytes& p : udp_payloads(shared_data(std::string("lidar_pcap/") + pcap), 7502)) {
    auto info = decoder->decode(p, out);
    EXPECT_TRUE(info) << info.error().message();
    if (!info) continue;
    ++s.packets;
    s.returns += info->returns;
    s.empty += info->empty_returns;
    EXPECT_EQ(info->invalid_columns, 0U);
    // Consecutive columns: the next packet starts where this one said it would (within 2 columns).
    if (previous_next >= 0 && std::llabs(info->t_first_ns - previous_next) > 200'000) ++s.gaps;
    previous_next = info->t_next_ns;
    for (std::size_t i = 0; i < info->returns; ++i) {
      s.frames.insert(out[i].frame_id);
      const float r = std::hypot(out[i].x_m, out[i].y_m, out[i].z_m);
      EXPECT_LT(r, 1048.6f) << "20-bit millimetres";
      if (r < 120.0f) ++s.within_120m;
      // Encoder angle 2 pi (1 - id / 1024) falls with the measurement id, except at a new frame.
      if (out[i].azimuth_rad > previous_az + 1e-6f) {
        EXPECT_GT(out[i].azimuth_rad - previous_az, 6.0f);
      }
      previous_az = out[i].azimuth_rad;
    }
  }
  return s;
}

TEST(LidarOusterDecoder, TheRealOs1_32FrameDecodesWhole) {
  const CaptureSummary s = decode_capture("OS-1-32-G_v2.1.1_1024x10.pcap", "OS-1-32-G_v2.1.1_1024x10.json");
  EXPECT_EQ(s.packets, 64U);
  EXPECT_EQ(s.returns + s.empty, 1024U * 32U);
  EXPECT_EQ(s.returns, 32768U - 5458U);
  EXPECT_EQ(s.gaps, 0U);
  EXPECT_EQ(s.frames, (std::set<std::uint16_t>{638}));
  EXPECT_GT(s.within_120m, s.returns * 99 / 100) << "the OS-1's rated range";
}

TEST(LidarOusterDecoder, TheRealOs1_64LegacyCaptureSpansThreeFrames) {
  const CaptureSummary s = decode_capture("ouster_os1_64_legacy.pcap", "ouster_os1_64_legacy.json");
  EXPECT_EQ(s.packets, 100U);
  EXPECT_EQ(s.returns + s.empty, 1600U * 64U);
  EXPECT_EQ(s.returns, 102400U - 10130U);
  EXPECT_EQ(s.gaps, 0U);
  EXPECT_EQ(s.frames, (std::set<std::uint16_t>{12072, 12073, 12074}));
  EXPECT_GT(s.within_120m, s.returns * 99 / 100);
}

}  // namespace
}  // namespace edgepose::test::lidar
