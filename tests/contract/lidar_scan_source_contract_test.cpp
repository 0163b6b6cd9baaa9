// SPDX-License-Identifier: Apache-2.0
// ScanSource contract for the lidar backends. PcapScanSource joins the typed SourceContract
// suite on all three real captures. UdpScanSource cannot: a socket never reaches end_of_stream,
// which DeliversEverySampleInOrderThenEnds requires; its tests below keep the same promises
// (lifecycle, order, double release, busy before consuming, restart) with timeout as the end.
#include <cmath>

#include "edgepose/hal/lidar/pcap_scan_source.hpp"
#include "edgepose/hal/lidar/udp_scan_source.hpp"
#include "lidar_test_packets.hpp"
#include "source_contract.hpp"
#include "test_files.hpp"

namespace edgepose::contract {
namespace {

using hal::Scan;
using hal::ScanSource;
using hal::lidar::LidarModel;
using hal::lidar::PcapScanSource;
using hal::lidar::UdpScanSource;

struct LidarScanChecks {
  using Source = ScanSource;
  static const core::FrameMeta& meta(const Scan& s) { return s.view.meta; }
  static void check(const Scan& s) {
    ASSERT_GT(s.view.size(), 0U);
    EXPECT_TRUE(s.view.has(core::kFieldXyz) && s.view.has(core::kFieldTime) && s.view.has(core::kFieldRing));
    EXPECT_EQ(s.view.meta.stamp.base, core::TimeBase::sensor);
    for (const core::Point& p : s.view.points) {
      ASSERT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m));
      ASSERT_GE(p.t_rel_s, 0.0f);
      ASSERT_LT(p.t_rel_s, 0.2f);
      ASSERT_LT(p.ring, 64);
    }
  }
};

std::unique_ptr<ScanSource> pcap_source(const std::string& capture, LidarModel model, std::uint32_t passes) {
  PcapScanSource::Config c;
  c.path = test::shared_data("lidar_pcap/" + capture + ".pcap");
  c.decoder.model = model;
  if (model == LidarModel::ouster) c.decoder.ouster_metadata = test::shared_data("lidar_pcap/" + capture + ".json");
  c.buffers = 2;
  c.passes = passes;
  return std::make_unique<PcapScanSource>(std::move(c));
}

// Two sweeps per pass (the capture wraps once), two passes.
struct PcapVlp16Case : LidarScanChecks {
  static std::size_t samples() { return 4; }
  static std::unique_ptr<ScanSource> make() { return pcap_source("velodyne_vlp16", LidarModel::velodyne_vlp16, 2); }
};
// One full frame per pass, three passes.
struct PcapOs1_32Case : LidarScanChecks {
  static std::size_t samples() { return 3; }
  static std::unique_ptr<ScanSource> make() { return pcap_source("OS-1-32-G_v2.1.1_1024x10", LidarModel::ouster, 3); }
};
// Three frames (partial, full, partial) in one pass.
struct PcapOs1_64LegacyCase : LidarScanChecks {
  static std::size_t samples() { return 3; }
  static std::unique_ptr<ScanSource> make() { return pcap_source("ouster_os1_64_legacy", LidarModel::ouster, 1); }
};

using LidarCases = ::testing::Types<PcapVlp16Case, PcapOs1_32Case, PcapOs1_64LegacyCase>;
INSTANTIATE_TYPED_TEST_SUITE_P(Lidar, SourceContract, LidarCases);

// --- UdpScanSource: the VLP-16 capture's payloads replayed to 127.0.0.1 by a sender thread.

constexpr std::int64_t kTimeoutNs = 2 * core::kNsPerS;

const std::vector<test::lidar::Bytes>& vlp16_payloads() {
  static const auto payloads = test::lidar::udp_payloads(test::shared_data("lidar_pcap/velodyne_vlp16.pcap"), 2368);
  return payloads;
}

std::unique_ptr<UdpScanSource> udp_source() {
  UdpScanSource::Config c;
  c.bind_address = "127.0.0.1";
  c.port = 0;  // ephemeral
  c.decoder.model = LidarModel::velodyne_vlp16;
  c.buffers = 2;
  auto source = std::make_unique<UdpScanSource>(std::move(c));
  EXPECT_TRUE(source->configure());
  return source;
}

TEST(LidarUdpContract, RealTimeCallsNeedStart) {
  UdpScanSource::Config c;
  c.bind_address = "127.0.0.1";
  c.port = 0;
  UdpScanSource source(c);
  EXPECT_EQ(source.acquire(0).error().code, core::Errc::invalid_state);
  EXPECT_EQ(source.start().error().code, core::Errc::invalid_state);
  ASSERT_TRUE(source.configure());
  EXPECT_NE(source.bound_port(), 0);
  EXPECT_EQ(source.acquire(0).error().code, core::Errc::invalid_state);
  EXPECT_EQ(source.stop().error().code, core::Errc::invalid_state);
}

// Three passes: each wraps once (a cut), and each new pass runs time backwards (another cut),
// so five sweeps complete; the sixth waits for a cut that never comes: timeout.
TEST(LidarUdpContract, DeliversEverySweepInOrderThenTimesOut) {
  auto source = udp_source();
  ASSERT_TRUE(source->start());
  test::lidar::UdpReplayer sender(vlp16_payloads(), source->bound_port(), 3);
  std::uint64_t previous = 0;
  for (int i = 0; i < 5; ++i) {
    auto scan = source->acquire(kTimeoutNs);
    ASSERT_TRUE(scan) << "sweep " << i << ": " << scan.error().message();
    if (i > 0) {
      EXPECT_EQ(scan->view.meta.sequence, previous + 1);
    }
    previous = scan->view.meta.sequence;
    EXPECT_GT(scan->view.meta.stamp.t_host_ns, 0);
    LidarScanChecks::check(*scan);
    ASSERT_TRUE(source->release(*scan));
  }
  sender.join();
  auto end = source->acquire(200 * core::kNsPerMs);
  ASSERT_FALSE(end);
  EXPECT_EQ(end.error().code, core::Errc::timeout);
  const hal::SourceStats st = source->stats();
  EXPECT_EQ(st.delivered, 5U);
  EXPECT_EQ(st.corrupt, 0U);
  EXPECT_EQ(st.timeouts, 1U);
  EXPECT_EQ(st.dropped, 2U) << "the two restarts of the replay are time discontinuities";
  EXPECT_EQ(source->lidar_stats().packets, 3U * 84U);
  EXPECT_TRUE(source->stop());
}

TEST(LidarUdpContract, ReleasingTwiceIsRefused) {
  auto source = udp_source();
  ASSERT_TRUE(source->start());
  test::lidar::UdpReplayer sender(vlp16_payloads(), source->bound_port(), 1);
  auto scan = source->acquire(kTimeoutNs);
  ASSERT_TRUE(scan);
  ASSERT_TRUE(source->release(*scan));
  EXPECT_EQ(source->release(*scan).error().code, core::Errc::invalid_argument);
}

TEST(LidarUdpContract, HoldingEveryBufferGivesBusyNotAnOverwrite) {
  auto source = udp_source();
  ASSERT_TRUE(source->start());
  test::lidar::UdpReplayer sender(vlp16_payloads(), source->bound_port(), 3);
  auto a = source->acquire(kTimeoutNs);
  auto b = source->acquire(kTimeoutNs);
  ASSERT_TRUE(a && b);
  auto busy = source->acquire(kTimeoutNs);
  ASSERT_FALSE(busy);
  EXPECT_EQ(busy.error().code, core::Errc::busy);
  EXPECT_EQ(source->stats().busy, 1U);
  ASSERT_TRUE(source->release(*a));
  auto next = source->acquire(kTimeoutNs);
  ASSERT_TRUE(next) << next.error().message();
  EXPECT_EQ(next->view.meta.sequence, b->view.meta.sequence + 1);
}

TEST(LidarUdpContract, RestartsAfterStop) {
  auto source = udp_source();
  ASSERT_TRUE(source->start());
  test::lidar::UdpReplayer sender(vlp16_payloads(), source->bound_port(), 3);
  auto first = source->acquire(kTimeoutNs);
  ASSERT_TRUE(first);
  ASSERT_TRUE(source->release(*first));
  ASSERT_TRUE(source->stop());
  EXPECT_EQ(source->acquire(0).error().code, core::Errc::invalid_state);
  ASSERT_TRUE(source->start());
  auto again = source->acquire(kTimeoutNs);
  ASSERT_TRUE(again) << again.error().message();
  EXPECT_GT(again->view.meta.sequence, first->view.meta.sequence);
}

TEST(LidarUdpContract, ForeignAndWrongSizeDatagramsAreCountedAsCorrupt) {
  auto source = udp_source();
  ASSERT_TRUE(source->start());
  std::vector<test::lidar::Bytes> traffic = {test::lidar::Bytes(512), test::lidar::Bytes(6464), test::lidar::Bytes(1207),
                                             test::lidar::Bytes(1206)};  // last: right size, no block flags
  traffic.insert(traffic.end(), vlp16_payloads().begin(), vlp16_payloads().end());
  traffic.insert(traffic.end(), vlp16_payloads().begin(), vlp16_payloads().begin() + 30);  // past the next wrap
  test::lidar::UdpReplayer sender(traffic, source->bound_port(), 1);
  auto a = source->acquire(kTimeoutNs);
  ASSERT_TRUE(a) << a.error().message();
  ASSERT_TRUE(source->release(*a));
  auto b = source->acquire(kTimeoutNs);
  ASSERT_TRUE(b) << b.error().message();
  EXPECT_EQ(source->stats().corrupt, 4U);
  EXPECT_EQ(source->lidar_stats().corrupt_packets, 4U);
}

TEST(LidarUdpContract, BindErrorsNameTheAddress) {
  UdpScanSource::Config c;
  c.bind_address = "lidar.local";
  EXPECT_EQ(UdpScanSource(c).configure().error().code, core::Errc::invalid_config);
  c.bind_address = "203.0.113.7";  // TEST-NET-3: not an address of this host
  c.port = 0;
  auto r = UdpScanSource(c).configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, core::Errc::io_error);
  EXPECT_NE(r.error().message().find("203.0.113.7"), std::string_view::npos);
}

}  // namespace
}  // namespace edgepose::contract
