// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations per acquire/release after warm-up for the lidar sources: PcapScanSource
// (VLP-16 and Ouster, looping), UdpScanSource fed by a sender thread, and a decoder rejecting
// bad packets. One test expects allocations, to show the counter sees this library's.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "edgepose/hal/lidar/pcap_scan_source.hpp"
#include "edgepose/hal/lidar/udp_scan_source.hpp"
#include "edgepose/hal/lidar/velodyne_decoder.hpp"
#include "lidar_test_packets.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

using hal::lidar::LidarModel;
using hal::lidar::PcapScanSource;
using hal::lidar::UdpScanSource;

constexpr int kWarmup = 3;
constexpr int kCycles = 50;
constexpr std::int64_t kTimeoutNs = 2 * core::kNsPerS;

void expect_free_cycles(hal::ScanSource& source) {
  for (int i = 0; i < kWarmup; ++i) {
    auto s = source.acquire(kTimeoutNs);
    ASSERT_TRUE(s) << s.error().message();
    ASSERT_TRUE(source.release(*s));
  }
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) {
    auto s = source.acquire(kTimeoutNs);
    ASSERT_TRUE(s) << s.error().message();
    ASSERT_TRUE(source.release(*s));
  }
  EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
}

PcapScanSource::Config looping(const std::string& capture, LidarModel model) {
  PcapScanSource::Config c;
  c.path = shared_data("lidar_pcap/" + capture + ".pcap");
  c.decoder.model = model;
  if (model == LidarModel::ouster) c.decoder.ouster_metadata = shared_data("lidar_pcap/" + capture + ".json");
  c.passes = 0;
  return c;
}

TEST(LidarAllocations, PcapScanSourceVlp16AcquireRelease) {
  PcapScanSource source(looping("velodyne_vlp16", LidarModel::velodyne_vlp16));
  ASSERT_TRUE(source.configure() && source.start());
  expect_free_cycles(source);
}

TEST(LidarAllocations, PcapScanSourceOusterAcquireRelease) {
  PcapScanSource source(looping("ouster_os1_64_legacy", LidarModel::ouster));
  ASSERT_TRUE(source.configure() && source.start());
  expect_free_cycles(source);
}

TEST(LidarAllocations, UdpScanSourceAcquireRelease) {
  UdpScanSource::Config c;
  c.bind_address = "127.0.0.1";
  c.port = 0;
  UdpScanSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  // The sender allocates nothing once running (its thread and payloads exist before the scope).
  lidar::UdpReplayer sender(lidar::udp_payloads(shared_data("lidar_pcap/velodyne_vlp16.pcap"), 2368), source.bound_port(), 0, 50);
  expect_free_cycles(source);
}

TEST(LidarAllocations, RejectingBadPacketsDoesNotAllocate) {
  const hal::lidar::VelodyneDecoder decoder({});
  std::vector<hal::lidar::LidarReturn> out(decoder.max_returns_per_packet());
  const lidar::Bytes bad(1206);
  AllocationScope scope;
  for (int i = 0; i < kCycles; ++i) ASSERT_FALSE(decoder.decode(bad, out));
  EXPECT_EQ(scope.counted().total(), 0U);
}

TEST(LidarAllocations, ConfigureAllocatesAndTheCounterSeesIt) {
  PcapScanSource source(looping("velodyne_vlp16", LidarModel::velodyne_vlp16));
  AllocationScope scope;
  ASSERT_TRUE(source.configure());
  EXPECT_GT(scope.counted().total(), 0U);
}

}  // namespace
}  // namespace edgepose::test
