// SPDX-License-Identifier: Apache-2.0
// ScanSource contract against the mock and every file-replay format (real lidar/bunny data).
#include <cmath>
#include <filesystem>

#include "edgepose/hal/mock/mock_scan_source.hpp"
#include "edgepose/hal/replay/file_scan_source.hpp"
#include "source_contract.hpp"
#include "test_files.hpp"

namespace edgepose::contract {
namespace {

using hal::Scan;
using hal::ScanSource;

struct ScanChecks {
  using Source = ScanSource;
  static const core::FrameMeta& meta(const Scan& s) { return s.view.meta; }
  static void check(const Scan& s) {
    ASSERT_GT(s.view.size(), 0U);
    EXPECT_TRUE(s.view.has(core::kFieldXyz));
    for (const core::Point& p : s.view.points) {
      ASSERT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m)) << "replay never hands out NaN points";
    }
  }
};

std::vector<core::Point> ring_sweep(int seed) {
  std::vector<core::Point> sweep;
  for (int i = 0; i < 360; ++i) {
    const float a = static_cast<float>(i) * 3.14159265f / 180.0f;
    sweep.push_back({10.0f * std::cos(a), 10.0f * std::sin(a), 0.1f * static_cast<float>(seed), 1.0f,
                     static_cast<float>(i) / 3600.0f, static_cast<std::uint16_t>(i % 16)});
  }
  return sweep;
}

struct MockCase : ScanChecks {
  static std::size_t samples() { return 5; }
  static std::unique_ptr<ScanSource> make() {
    hal::mock::MockScanSource::Config c;
    for (int i = 0; i < 5; ++i) c.sweeps.push_back(ring_sweep(i));
    c.script = hal::mock::MockScript::samples(5);
    c.buffers = 2;
    return std::make_unique<hal::mock::MockScanSource>(std::move(c));
  }
};

std::unique_ptr<ScanSource> file_source(const std::string& path, hal::replay::CloudFormat format) {
  hal::replay::FileScanSource::Config c;
  c.path = path;
  c.format = format;
  c.buffers = 2;
  return std::make_unique<hal::replay::FileScanSource>(std::move(c));
}

// Four real clouds in each format: the two outdoor lidar scans and the two bunny scans.
const std::vector<std::string>& real_clouds() {
  static const std::vector<std::string> files = {
      test::shared_data("lidar_pair_outdoor/251370668.pcd"), test::shared_data("lidar_pair_outdoor/251371071.pcd"),
      test::shared_data("bunny/bun0.pcd"), test::shared_data("bunny/bun4.pcd")};
  return files;
}

struct PcdCase : ScanChecks {
  static std::size_t samples() { return 4; }
  static std::unique_ptr<ScanSource> make() {
    static const std::string dir = [] {
      const std::string d = test::scratch_dir("contract-pcd");
      for (const auto& f : real_clouds()) std::filesystem::copy_file(f, d + "/" + std::filesystem::path(f).filename().string());
      return d;
    }();
    return file_source(dir, hal::replay::CloudFormat::pcd);
  }
};

struct KittiCase : ScanChecks {
  static std::size_t samples() { return 4; }
  static std::unique_ptr<ScanSource> make() {
    static const std::string dir = [] {
      const std::string d = test::scratch_dir("contract-kitti");
      int i = 0;
      for (const auto& f : real_clouds()) test::write_kitti_bin(d + "/00000" + std::to_string(i++) + ".bin", test::load_cloud(f));
      return d;
    }();
    return file_source(dir, hal::replay::CloudFormat::kitti_bin);
  }
};

struct PlyCase : ScanChecks {
  static std::size_t samples() { return 4; }
  static std::unique_ptr<ScanSource> make() {
    static const std::string dir = [] {
      const std::string d = test::scratch_dir("contract-ply");
      std::filesystem::copy_file(test::shared_data("rgbd_redwood/knot.ply"), d + "/0_knot.ply");  // binary little-endian
      test::write_ascii_ply(d + "/1_bun0.ply", test::load_cloud(test::shared_data("bunny/bun0.pcd")));
      test::write_ascii_ply(d + "/2_bun4.ply", test::load_cloud(test::shared_data("bunny/bun4.pcd")));
      test::write_ascii_ply(d + "/3_outdoor.ply", test::load_cloud(real_clouds()[0]));
      return d;
    }();
    return file_source(dir, hal::replay::CloudFormat::ply);
  }
};

using ScanCases = ::testing::Types<MockCase, PcdCase, KittiCase, PlyCase>;
INSTANTIATE_TYPED_TEST_SUITE_P(Scan, SourceContract, ScanCases);

// The replay-specific half of the contract: the same file gives the same points in every format.
TEST(ScanSourceReplay, KittiCopyOfARealScanMatchesTheOriginal) {
  auto pcd = PcdCase::make();
  auto kitti = KittiCase::make();
  ASSERT_TRUE(pcd->configure() && pcd->start() && kitti->configure() && kitti->start());
  auto a = pcd->acquire(0);
  auto b = kitti->acquire(0);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->view.size(), b->view.size());
  EXPECT_EQ(a->view.size(), 69088U);  // the header's POINTS of 251370668.pcd
  for (std::size_t i = 0; i < a->view.size(); i += 997) {
    EXPECT_EQ(a->view.points[i].x_m, b->view.points[i].x_m);
    EXPECT_EQ(a->view.points[i].intensity, b->view.points[i].intensity);
  }
}

TEST(ScanSourceReplay, MissingPathFailsAtConfigureNamingIt) {
  auto source = file_source("/nonexistent/scans", hal::replay::CloudFormat::pcd);
  auto r = source->configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, core::Errc::not_found);
  EXPECT_NE(r.error().message().find("/nonexistent/scans"), std::string_view::npos);
}

TEST(ScanSourceReplay, ACorruptFileIsCountedAndTheNextOneStillPlays) {
  const std::string d = test::scratch_dir("replay-corrupt");
  test::write_kitti_bin(d + "/000000.bin", test::load_cloud(test::shared_data("bunny/bun0.pcd")));
  test::write_bytes(d + "/000001.bin", std::string(30, '\x01'));  // 30 bytes: not whole points
  test::write_kitti_bin(d + "/000002.bin", test::load_cloud(test::shared_data("bunny/bun4.pcd")));
  auto source = file_source(d, hal::replay::CloudFormat::kitti_bin);
  ASSERT_TRUE(source->configure() && source->start());
  auto first = source->acquire(0);
  ASSERT_TRUE(first);
  ASSERT_TRUE(source->release(*first));
  auto bad = source->acquire(0);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, core::Errc::truncated);
  EXPECT_NE(bad.error().message().find("000001.bin"), std::string_view::npos);
  auto third = source->acquire(0);
  ASSERT_TRUE(third);
  EXPECT_EQ(third->view.meta.sequence, first->view.meta.sequence + 1) << "sequence counts delivered sweeps";
  EXPECT_EQ(source->stats().corrupt, 1U);
  EXPECT_EQ(source->stats().delivered, 2U);
}

TEST(ScanSourceReplay, SweepsBeyondCapacityAreCutAndCounted) {
  hal::replay::FileScanSource::Config c;
  c.path = test::shared_data("bunny/bun0.pcd");
  c.max_points = 100;
  hal::replay::FileScanSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  auto scan = source.acquire(0);
  ASSERT_TRUE(scan);
  EXPECT_EQ(scan->view.size(), 100U);
  EXPECT_EQ(source.stats().points_dropped, 397U - 100U);
}

TEST(ScanSourceMock, ScriptedFaultsAreReportedAndCounted) {
  using hal::mock::MockStep;
  using hal::mock::MockStepKind;
  hal::mock::MockScanSource::Config c;
  c.sweeps = {ring_sweep(0)};
  c.script = hal::mock::MockScript({{MockStepKind::sample, 0}, {MockStepKind::timeout, 0}, {MockStepKind::disconnect, 0},
                                    {MockStepKind::corrupt, 0}, {MockStepKind::sample, 0}}, false);
  hal::mock::MockScanSource source(std::move(c));
  ASSERT_TRUE(source.configure() && source.start());
  auto s = source.acquire(0);
  ASSERT_TRUE(s);
  ASSERT_TRUE(source.release(*s));
  EXPECT_EQ(source.acquire(0).error().code, core::Errc::timeout);
  EXPECT_EQ(source.acquire(0).error().code, core::Errc::disconnected);
  EXPECT_EQ(source.acquire(0).error().code, core::Errc::corrupt_data);
  ASSERT_TRUE(source.acquire(0));
  const hal::SourceStats st = source.stats();
  EXPECT_EQ(st.timeouts, 1U);
  EXPECT_EQ(st.disconnects, 1U);
  EXPECT_EQ(st.reconnects, 1U);
  EXPECT_EQ(st.corrupt, 1U);
  EXPECT_EQ(st.delivered, 2U);
}

}  // namespace
}  // namespace edgepose::contract
