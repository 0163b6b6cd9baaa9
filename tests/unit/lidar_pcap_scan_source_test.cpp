// SPDX-License-Identifier: Apache-2.0
// PcapScanSource on the real captures: sweeps per file, points per sweep, times and rings,
// looping, recorded pace, capacity, and bad packets or files counted and skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "edgepose/hal/lidar/pcap_scan_source.hpp"
#include "lidar_test_packets.hpp"
#include "test_files.hpp"

namespace edgepose::test::lidar {
namespace {

using hal::lidar::LidarModel;
using hal::lidar::PcapScanSource;

PcapScanSource::Config vlp16(const std::string& path = shared_data("lidar_pcap/velodyne_vlp16.pcap")) {
  PcapScanSource::Config c;
  c.path = path;
  c.decoder.model = LidarModel::velodyne_vlp16;
  return c;
}

PcapScanSource::Config ouster(const std::string& capture) {
  PcapScanSource::Config c;
  c.path = shared_data("lidar_pcap/" + capture + ".pcap");
  c.decoder.model = LidarModel::ouster;
  c.decoder.ouster_metadata = shared_data("lidar_pcap/" + capture + ".json");
  return c;
}

struct Sweep {
  std::size_t points = 0;
  float t_max_s = 0;
  std::uint16_t ring_max = 0;
  std::int64_t t_sample_ns = 0;
};

// Plays a source to its end; checks every point on the way.
std::vector<Sweep> play(PcapScanSource& source) {
  std::vector<Sweep> sweeps;
  EXPECT_TRUE(source.configure());
  EXPECT_TRUE(source.start());
  for (;;) {
    auto scan = source.acquire(0);
    if (!scan) {
      EXPECT_EQ(scan.error().code, core::Errc::end_of_stream) << scan.error().message();
      break;
    }
    Sweep s;
    s.points = scan->view.size();
    s.t_sample_ns = scan->view.meta.stamp.t_sample_ns;
    EXPECT_EQ(scan->view.meta.stamp.base, core::TimeBase::sensor);
    EXPECT_TRUE(scan->view.has(core::kFieldTime) && scan->view.has(core::kFieldRing) && scan->view.has(core::kFieldIntensity));
    float previous = 0;
    for (const core::Point& p : scan->view.points) {
      EXPECT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m));
      EXPECT_GE(p.t_rel_s, previous) << "points are in time order";
      previous = p.t_rel_s;
      s.ring_max = std::max(s.ring_max, p.ring);
    }
    s.t_max_s = previous;
    EXPECT_EQ(scan->view.points.front().t_rel_s, 0.0f);
    sweeps.push_back(s);
    EXPECT_TRUE(source.release(*scan));
  }
  return sweeps;
}

TEST(LidarPcapScanSource, Vlp16CaptureGivesTwoSweepsCutAtTheWrap) {
  PcapScanSource source(vlp16());
  const auto sweeps = play(source);
  ASSERT_EQ(sweeps.size(), 2U) << "250.4 deg -> 360 deg, then 0 deg -> 290.8 deg";
  const auto st = source.stats();
  const auto lst = source.lidar_stats();
  EXPECT_EQ(st.delivered, 2U);
  EXPECT_EQ(st.corrupt, 0U);
  EXPECT_EQ(st.dropped, 0U);
  EXPECT_EQ(st.points_dropped, 0U);
  EXPECT_EQ(lst.packets, 84U);
  EXPECT_EQ(source.pcap_stats().other_port, 16U);
  EXPECT_EQ(sweeps[0].points + sweeps[1].points + lst.empty_returns, 84U * 384U);
  EXPECT_EQ(sweeps[0].ring_max, 15);
  // 23 of the 84 packets come before the wrap; a packet lasts 1.327 ms.
  EXPECT_NEAR(sweeps[0].t_max_s, 23 * 1.327e-3, 1.5e-3);
  EXPECT_NEAR(sweeps[1].t_max_s, 61 * 1.327e-3, 1.5e-3);
  EXPECT_EQ(sweeps[0].t_sample_ns, 332'917'037'000LL) << "the first packet's time past the hour";
  std::printf("VLP-16 sweeps: %zu + %zu points, %llu empty returns\n", sweeps[0].points, sweeps[1].points,
              static_cast<unsigned long long>(lst.empty_returns));
}

TEST(LidarPcapScanSource, Vlp16CutAngleAtTheStartGivesOneFullRevolution) {
  auto c = vlp16();
  c.cut_azimuth_deg = 250.0;
  PcapScanSource source(c);
  const auto sweeps = play(source);
  ASSERT_EQ(sweeps.size(), 2U);
  EXPECT_NEAR(sweeps[0].t_max_s, 0.1, 0.003) << "600 rpm: one revolution in 100 ms";
  std::printf("VLP-16 cut at 250 deg: %zu + %zu points\n", sweeps[0].points, sweeps[1].points);
}

TEST(LidarPcapScanSource, Os1_32CaptureIsOneSweepOf1024Columns) {
  PcapScanSource source(ouster("OS-1-32-G_v2.1.1_1024x10"));
  const auto sweeps = play(source);
  ASSERT_EQ(sweeps.size(), 1U);
  EXPECT_EQ(sweeps[0].points, 32768U - 5458U);
  EXPECT_EQ(sweeps[0].ring_max, 31);
  EXPECT_NEAR(sweeps[0].t_max_s, 0.0999, 0.001) << "1023 columns after the first, 97.7 us apart";
  EXPECT_EQ(source.lidar_stats().empty_returns, 5458U);
  EXPECT_EQ(source.stats().dropped, 0U);
  EXPECT_EQ(source.stats().corrupt, 0U);
}

TEST(LidarPcapScanSource, Os1_64LegacyCaptureCutsAtEachFrame) {
  PcapScanSource source(ouster("ouster_os1_64_legacy"));
  const auto sweeps = play(source);
  ASSERT_EQ(sweeps.size(), 3U) << "frames 12072 (ids 800..1023), 12073 (all 1024), 12074 (ids 0..351)";
  EXPECT_EQ(sweeps[1].ring_max, 63);
  EXPECT_NEAR(sweeps[1].t_max_s, 0.0999, 0.002);
  EXPECT_EQ(sweeps[0].points + sweeps[1].points + sweeps[2].points, 102400U - 10130U);
  EXPECT_EQ(source.stats().dropped, 0U);
  std::printf("OS1-64 sweeps: %zu + %zu + %zu points\n", sweeps[0].points, sweeps[1].points, sweeps[2].points);
}

TEST(LidarPcapScanSource, PassesReplayTheFileWithoutCountingTheLoopAsAGap) {
  auto c = vlp16();
  c.passes = 3;
  PcapScanSource source(c);
  const auto sweeps = play(source);
  EXPECT_EQ(sweeps.size(), 6U);
  EXPECT_EQ(source.stats().dropped, 0U);
  EXPECT_EQ(sweeps[2].points, sweeps[0].points);
}

TEST(LidarPcapScanSource, RecordedPaceTakesTheCapturesTimeAndTimesOutMeanwhile) {
  auto c = vlp16();
  c.pace = PcapScanSource::Pace::recorded;
  PcapScanSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  const std::int64_t t0 = core::monotonic_now_ns();
  auto early = source.acquire(5 * core::kNsPerMs);
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().code, core::Errc::timeout);
  EXPECT_EQ(source.stats().timeouts, 1U);
  auto first = source.acquire(core::kNsPerS);
  ASSERT_TRUE(first) << first.error().message();
  ASSERT_TRUE(source.release(*first));
  auto second = source.acquire(core::kNsPerS);
  ASSERT_TRUE(second);
  const double elapsed_s = static_cast<double>(core::monotonic_now_ns() - t0) * 1e-9;
  EXPECT_GT(elapsed_s, 0.105) << "the capture spans 110 ms";
  EXPECT_LT(elapsed_s, 0.5);
  EXPECT_EQ(first->view.size() + second->view.size() + source.lidar_stats().empty_returns, 84U * 384U)
      << "the timeout lost nothing";
}

TEST(LidarPcapScanSource, SweepsBeyondCapacityAreCutAndCounted) {
  auto c = vlp16();
  c.max_points = 1000;
  PcapScanSource source(c);
  const auto sweeps = play(source);
  ASSERT_EQ(sweeps.size(), 2U);
  EXPECT_EQ(sweeps[0].points, 1000U);
  EXPECT_EQ(source.stats().points_dropped + 2000U + source.lidar_stats().empty_returns, 84U * 384U);
}

TEST(LidarPcapScanSource, BadPacketsInACaptureAreCountedAndSkipped) {
  const auto good = udp_payloads(shared_data("lidar_pcap/velodyne_vlp16.pcap"), 2368);
  std::vector<UdpRecord> records;
  for (std::size_t i = 0; i < good.size(); ++i) {
    records.push_back({good[i], 2368, static_cast<std::int64_t>(i) * 1'000'000});
    if (i == 10) records.push_back({Bytes(512), 2368});  // a position packet sent to the data port
    if (i == 40) {
      Bytes flag = good[i];
      flag[300] = std::byte{0};
      records.push_back({flag, 2368});  // a broken block flag
    }
  }
  const std::string path = scratch_dir("pcap-source-bad") + "/bad.pcap";
  write_pcap(path, records);
  PcapScanSource source(vlp16(path));
  const auto sweeps = play(source);
  EXPECT_EQ(sweeps.size(), 2U);
  EXPECT_EQ(source.stats().corrupt, 2U);
  EXPECT_EQ(source.lidar_stats().corrupt_packets, 2U);
  EXPECT_EQ(source.lidar_stats().packets, 84U);
  EXPECT_EQ(source.last_error().code, core::Errc::corrupt_data);
}

TEST(LidarPcapScanSource, ATruncatedCaptureReportsOnceThenDeliversWhatItHad) {
  const std::string full = read_bytes(shared_data("lidar_pcap/velodyne_vlp16.pcap"));
  const std::string path = scratch_dir("pcap-source-cut") + "/cut.pcap";
  write_bytes(path, full.substr(0, full.size() - 700));
  PcapScanSource source(vlp16(path));
  ASSERT_TRUE(source.configure() && source.start());
  auto first = source.acquire(0);
  ASSERT_TRUE(first);
  auto cut = source.acquire(0);
  ASSERT_FALSE(cut);
  EXPECT_EQ(cut.error().code, core::Errc::truncated);
  EXPECT_NE(cut.error().message().find("cut.pcap"), std::string_view::npos);
  auto rest = source.acquire(0);
  ASSERT_TRUE(rest) << "the partial sweep before the cut";
  EXPECT_GT(rest->view.size(), 0U);
  EXPECT_EQ(source.acquire(0).error().code, core::Errc::end_of_stream);
  EXPECT_EQ(source.stats().corrupt, 1U);
}

TEST(LidarPcapScanSource, ConfigureErrorsNameTheProblem) {
  PcapScanSource missing(vlp16("/nonexistent/capture.pcap"));
  auto m = missing.configure();
  EXPECT_EQ(m.error().code, core::Errc::not_found);
  EXPECT_NE(m.error().message().find("/nonexistent/capture.pcap"), std::string_view::npos);
  auto c = vlp16();
  c.decoder.model = LidarModel::ouster;
  EXPECT_EQ(PcapScanSource(c).configure().error().code, core::Errc::invalid_config);
  c = vlp16();
  c.buffers = 1;
  EXPECT_EQ(PcapScanSource(c).configure().error().code, core::Errc::invalid_config);
  c = vlp16();
  c.cut_azimuth_deg = 400;
  EXPECT_EQ(PcapScanSource(c).configure().error().code, core::Errc::invalid_config);
}

}  // namespace
}  // namespace edgepose::test::lidar
