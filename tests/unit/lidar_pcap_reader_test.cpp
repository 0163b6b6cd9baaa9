// SPDX-License-Identifier: Apache-2.0
// PcapReader: the real captures, both byte orders and stamp resolutions, VLAN tags, skipped
// frames (fragments, TCP, other ports, malformed), and truncated or garbled files.
#include <gtest/gtest.h>

#include "edgepose/hal/lidar/pcap_reader.hpp"
#include "lidar_test_packets.hpp"
#include "test_files.hpp"

namespace edgepose::test::lidar {
namespace {

using hal::lidar::PcapReader;

Bytes payload(std::size_t n, std::uint8_t seed) {
  Bytes b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::byte>((i + seed) & 0xFF);
  return b;
}

TEST(LidarPcapReader, TheRealVlp16CaptureHas84DataAnd16PositionPackets) {
  PcapReader reader;
  ASSERT_TRUE(reader.open(shared_data("lidar_pcap/velodyne_vlp16.pcap")));
  std::size_t n = 0;
  auto first = reader.next(2368);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->payload.size(), 1206U);
  EXPECT_EQ(first->t_ns, 1415644617383637000LL);
  EXPECT_EQ(first->dst_ipv4, 0xFFFFFFFFU);
  for (auto d = first; d; d = reader.next(2368)) ++n;
  EXPECT_EQ(n, 84U);
  EXPECT_EQ(reader.stats().records, 100U);
  EXPECT_EQ(reader.stats().other_port, 16U);
  EXPECT_EQ(reader.next(2368).error().code, core::Errc::end_of_stream);
  ASSERT_TRUE(reader.rewind());
  n = 0;
  for (auto d = reader.next(0); d; d = reader.next(0)) ++n;
  EXPECT_EQ(n, 100U) << "port 0: every UDP datagram";
}

TEST(LidarPcapReader, BothByteOrdersNanosecondStampsAndVlanTags) {
  for (const bool big : {false, true}) {
    for (const bool nano : {false, true}) {
      const std::string path = scratch_dir("pcap-order") + "/f.pcap";
      write_pcap(path, {{payload(100, 1), 2368, 1'500'000'123'456'789, false},
                        {payload(7, 2), 2368, 1'500'000'124'000'001, true}},
                 {big, nano});
      PcapReader reader;
      ASSERT_TRUE(reader.open(path));
      auto a = reader.next(2368);
      ASSERT_TRUE(a) << a.error().message();
      EXPECT_EQ(Bytes(a->payload.begin(), a->payload.end()), payload(100, 1));
      EXPECT_EQ(a->t_ns, nano ? 1'500'000'123'456'789 : 1'500'000'123'456'000);
      EXPECT_EQ(a->src_port, 2368);
      EXPECT_EQ(a->src_ipv4, 0xC0A8010AU);
      auto b = reader.next(2368);
      ASSERT_TRUE(b);
      EXPECT_EQ(Bytes(b->payload.begin(), b->payload.end()), payload(7, 2)) << "802.1Q tagged";
      EXPECT_EQ(b->offset, 24U + 16U + 42U + 100U);
    }
  }
}

TEST(LidarPcapReader, FragmentsNonUdpAndMalformedFramesAreCountedAndSkipped) {
  const std::string path = scratch_dir("pcap-skip") + "/f.pcap";
  UdpRecord fragment{payload(50, 0), 2368};
  fragment.ip_flags_fragment = 0x2000;  // more fragments follow
  UdpRecord tcp{payload(50, 0), 2368};
  tcp.protocol = 6;
  write_pcap(path, {fragment, tcp, {payload(10, 0), 9999}, {payload(20, 3), 2368}});
  // Append a record whose frame is 20 bytes of Ethernet/IPv4 header only.
  std::string bytes = read_bytes(path);
  const std::string header("\x01\x00\x00\x00\x00\x00\x00\x00\x14\x00\x00\x00\x14\x00\x00\x00", 16);
  std::string frame(20, '\0');
  frame[12] = '\x08';
  frame[14] = '\x45';
  write_bytes(path, bytes + header + frame);

  PcapReader reader;
  ASSERT_TRUE(reader.open(path));
  auto d = reader.next(2368);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->payload.size(), 20U);
  EXPECT_EQ(reader.next(2368).error().code, core::Errc::end_of_stream);
  EXPECT_EQ(reader.stats().fragments, 1U);
  EXPECT_EQ(reader.stats().not_udp, 1U);
  EXPECT_EQ(reader.stats().other_port, 1U);
  EXPECT_EQ(reader.stats().malformed, 1U);
  EXPECT_EQ(reader.stats().datagrams, 1U);
}

TEST(LidarPcapReader, ATruncatedCaptureNamesTheFileAndOffsetThenEnds) {
  const std::string full = read_bytes(shared_data("lidar_pcap/velodyne_vlp16.pcap"));
  const std::string path = scratch_dir("pcap-cut") + "/cut.pcap";
  write_bytes(path, full.substr(0, 24 + 3 * (16 + 1248) + 500));  // inside the 4th record's bytes
  PcapReader reader;
  ASSERT_TRUE(reader.open(path));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(reader.next(0));
  auto cut = reader.next(0);
  ASSERT_FALSE(cut);
  EXPECT_EQ(cut.error().code, core::Errc::truncated);
  EXPECT_NE(cut.error().message().find("cut.pcap: record at offset 3816"), std::string_view::npos) << cut.error().message();
  EXPECT_EQ(reader.next(0).error().code, core::Errc::end_of_stream);

  write_bytes(path, full.substr(0, 24 + 10));  // inside the first record header
  ASSERT_TRUE(reader.open(path));
  EXPECT_EQ(reader.next(0).error().code, core::Errc::truncated);
}

TEST(LidarPcapReader, AGarbledRecordLengthIsCorruptNotACrash) {
  std::string bytes = read_bytes(shared_data("lidar_pcap/velodyne_vlp16.pcap"));
  bytes[24 + 8 + 3] = '\x7F';  // first record's captured length ~2 GB
  const std::string path = scratch_dir("pcap-garbled") + "/g.pcap";
  write_bytes(path, bytes);
  PcapReader reader;
  ASSERT_TRUE(reader.open(path));
  auto r = reader.next(0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, core::Errc::corrupt_data);
  EXPECT_NE(r.error().message().find("offset 24"), std::string_view::npos);
}

TEST(LidarPcapReader, BadGlobalHeadersAreRefusedAtOpen) {
  const std::string d = scratch_dir("pcap-headers");
  PcapReader reader;
  EXPECT_EQ(reader.open(d + "/missing.pcap").error().code, core::Errc::not_found);
  write_bytes(d + "/short.pcap", std::string("\xD4\xC3\xB2\xA1", 4));
  EXPECT_EQ(reader.open(d + "/short.pcap").error().code, core::Errc::truncated);
  write_bytes(d + "/text.pcap", std::string(24, 'x'));
  auto text = reader.open(d + "/text.pcap");
  EXPECT_EQ(text.error().code, core::Errc::corrupt_data);
  EXPECT_NE(text.error().message().find("text.pcap"), std::string_view::npos);
  std::string ng(24, '\0');
  ng.replace(0, 4, "\x0A\x0D\x0D\x0A", 4);
  write_bytes(d + "/ng.pcap", ng);
  EXPECT_EQ(reader.open(d + "/ng.pcap").error().code, core::Errc::unsupported);
  std::string raw = read_bytes(shared_data("lidar_pcap/velodyne_vlp16.pcap")).substr(0, 24);
  raw[20] = '\x65';  // link type 101 (raw IP)
  write_bytes(d + "/raw.pcap", raw);
  EXPECT_EQ(reader.open(d + "/raw.pcap").error().code, core::Errc::unsupported);
}

}  // namespace
}  // namespace edgepose::test::lidar
