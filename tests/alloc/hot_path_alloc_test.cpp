// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations per cycle after warm-up, for every hot path the foundation has:
// replay and mock sources (acquire/release), sinks (publish), CAN and Modbus calls, the
// placeholder estimator. Each test warms up, then counts over many cycles.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>

#include "alloc_counter.hpp"
#include "edgepose/est/scan_centroid.hpp"
#include "edgepose/hal/mock/mock_can_bus.hpp"
#include "edgepose/hal/mock/mock_frame_source.hpp"
#include "edgepose/hal/mock/mock_modbus_link.hpp"
#include "edgepose/hal/mock/mock_pose_sink.hpp"
#include "edgepose/hal/mock/mock_scan_source.hpp"
#include "edgepose/hal/replay/candump_can_bus.hpp"
#include "edgepose/hal/replay/file_scan_source.hpp"
#include "edgepose/hal/replay/image_folder_frame_source.hpp"
#include "edgepose/hal/replay/pose_file_sink.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

constexpr int kWarmup = 3;
constexpr int kCycles = 50;

template <typename Source>
void expect_free_cycles(Source& source, int warmup, int cycles) {
  for (int i = 0; i < warmup; ++i) {
    auto s = source.acquire(0);
    ASSERT_TRUE(s) << s.error().message();
    ASSERT_TRUE(source.release(*s));
  }
  AllocationScope scope;
  for (int i = 0; i < cycles; ++i) {
    auto s = source.acquire(0);
    ASSERT_TRUE(s);
    ASSERT_TRUE(source.release(*s));
  }
  EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
}

hal::replay::FileScanSource looping_replay(const std::string& path, hal::replay::CloudFormat format) {
  hal::replay::FileScanSource::Config c;
  c.path = path;
  c.format = format;
  c.loop = true;
  return hal::replay::FileScanSource(c);
}

TEST(HotPathAllocations, ReplayScanSourceKittiAcquireRelease) {
  const std::string d = scratch_dir("alloc-kitti");
  write_kitti_bin(d + "/000000.bin", load_cloud(shared_data("lidar_pair_outdoor/251370668.pcd")));
  write_kitti_bin(d + "/000001.bin", load_cloud(shared_data("lidar_pair_outdoor/251371071.pcd")));
  auto source = looping_replay(d, hal::replay::CloudFormat::kitti_bin);
  ASSERT_TRUE(source.configure() && source.start());
  expect_free_cycles(source, kWarmup, kCycles);
}

TEST(HotPathAllocations, ReplayScanSourcePcdBinaryAndAscii) {
  const std::string d = scratch_dir("alloc-pcd");
  std::filesystem::copy_file(shared_data("lidar_pair_outdoor/251370668.pcd"), d + "/a.pcd");
  std::filesystem::copy_file(shared_data("bunny/bun0.pcd"), d + "/b.pcd");
  auto source = looping_replay(d, hal::replay::CloudFormat::pcd);
  ASSERT_TRUE(source.configure() && source.start());
  expect_free_cycles(source, kWarmup, kCycles);
}

TEST(HotPathAllocations, ReplayScanSourcePly) {
  auto source = looping_replay(shared_data("rgbd_redwood/knot.ply"), hal::replay::CloudFormat::ply);
  ASSERT_TRUE(source.configure() && source.start());
  expect_free_cycles(source, kWarmup, kCycles);
}

TEST(HotPathAllocations, ReplayRejectingACorruptFileDoesNotAllocateEither) {
  const std::string d = scratch_dir("alloc-corrupt");
  write_bytes(d + "/000000.bin", std::string(30, '\x01'));
  auto source = looping_replay(d, hal::replay::CloudFormat::kitti_bin);
  ASSERT_TRUE(source.configure() && source.start());
  (void)source.acquire(0);
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) ASSERT_FALSE(source.acquire(0));
  EXPECT_EQ(scope.counted().total(), 0U);
}

TEST(HotPathAllocations, ImageFolderPnmAcquireRelease) {
  const std::string d = scratch_dir("alloc-pnm");
  write_pnm(d + "/a.ppm", 320, 240, 3, 0);
  write_pnm(d + "/b.ppm", 320, 240, 3, 1);
  hal::replay::ImageFolderFrameSource::Config c;
  c.path = d;
  c.loop = true;
  hal::replay::ImageFolderFrameSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  expect_free_cycles(source, kWarmup, kCycles);
}

TEST(HotPathAllocations, MockSourcesAcquireRelease) {
  hal::mock::MockScanSource::Config sc;
  sc.sweeps = {std::vector<core::Point>(5000)};
  sc.script = hal::mock::MockScript::samples(1, true);
  hal::mock::MockScanSource scans(std::move(sc));
  ASSERT_TRUE(scans.configure() && scans.start());
  expect_free_cycles(scans, kWarmup, kCycles);

  hal::mock::MockFrameSource::Config fc;
  fc.images = {hal::mock::make_test_image(64, 64, core::PixelFormat::mono8, 0)};
  fc.script = hal::mock::MockScript::samples(1, true);
  hal::mock::MockFrameSource frames(std::move(fc));
  ASSERT_TRUE(frames.configure() && frames.start());
  expect_free_cycles(frames, kWarmup, kCycles);
}

TEST(HotPathAllocations, SinksPublish) {
  core::PoseMsg pose;
  pose.status = core::PoseStatus::ok;
  pose.covariance.setIdentity();
  hal::mock::MockPoseSink mock({kCycles + kWarmup});
  hal::replay::PoseFileSink csv({scratch_dir("alloc-sink") + "/p.csv", hal::replay::PoseFileSink::Format::csv, false});
  hal::replay::PoseFileSink kitti({scratch_dir("alloc-sink-k") + "/p.txt", hal::replay::PoseFileSink::Format::kitti, false});
  for (hal::PoseSink* sink : std::array<hal::PoseSink*, 3>{&mock, &csv, &kitti}) {
    ASSERT_TRUE(sink->configure() && sink->start());
    for (int i = 0; i < kWarmup; ++i) ASSERT_TRUE(sink->publish(pose));
    AllocationScope scope;
    for (int i = 0; i < kCycles; ++i) ASSERT_TRUE(sink->publish(pose));
    EXPECT_EQ(scope.counted().total(), 0U) << sink->backend() << " news " << scope.counted().news;
  }
}

TEST(HotPathAllocations, CanAndModbusCalls) {
  hal::mock::MockCanBus can({});
  hal::replay::CandumpCanBus candump({"", scratch_dir("alloc-can") + "/tx.log", "vcan0"});
  hal::mock::MockModbusLink modbus({128});
  ASSERT_TRUE(can.configure() && can.start() && candump.configure() && candump.start());
  ASSERT_TRUE(modbus.configure() && modbus.start());
  const hal::CanFrame frame{0x100, false, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}, 0};
  std::array<std::uint16_t, 16> regs{};
  ASSERT_TRUE(candump.send(frame, 0));
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    ASSERT_TRUE(can.send(frame, 0));
    ASSERT_TRUE(candump.send(frame, 0));
    ASSERT_TRUE(modbus.write_registers(0, regs));
    ASSERT_TRUE(modbus.read_registers(0, regs));
  }
  EXPECT_EQ(scope.counted().total(), 0U);
}

TEST(HotPathAllocations, ScanCentroidUpdate) {
  const std::vector<core::Point> cloud = load_cloud(shared_data("lidar_pair_outdoor/251370668.pcd"));
  const core::PointsView view{cloud, core::kFieldXyz, {}};
  const est::ScanCentroid estimator({10, 200.0f});
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    const auto r = estimator.update(view);
    const core::PoseMsg pose = est::ScanCentroid::to_pose(r, view.meta, static_cast<std::uint64_t>(i));
    ASSERT_EQ(pose.status, core::PoseStatus::ok);
  }
  EXPECT_EQ(scope.counted().total(), 0U);
}

}  // namespace
}  // namespace edgepose::test
