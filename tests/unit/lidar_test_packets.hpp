// SPDX-License-Identifier: Apache-2.0
// Hand-built lidar packets and pcap files with known contents, for the lidar HAL tests.
#pragma once

#include <cstddef>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "edgepose/hal/lidar/ouster_metadata.hpp"

namespace edgepose::test::lidar {

using Bytes = std::vector<std::byte>;

/// A Velodyne data packet: every block flagged 0xFFEE with azimuth azimuth0 + block * step
/// (0.01 deg, wrapped), every channel at `distance` (2 mm units) and reflectivity `refl`.
Bytes velodyne_packet(std::uint16_t azimuth0, std::uint16_t step, std::uint16_t distance, std::uint8_t refl,
                      std::uint32_t t_us, std::uint8_t mode = 0x37, std::uint8_t product = 0x22);
/// Sets one channel of one block of a Velodyne packet.
void set_velodyne_channel(Bytes& packet, std::size_t block, std::size_t channel, std::uint16_t distance, std::uint8_t refl);

/// One Ouster column to build.
struct OusterColumn {
  std::uint64_t t_ns = 0;
  std::uint16_t measurement_id = 0;
  std::uint16_t frame_id = 0;
  bool valid = true;
  std::vector<std::uint32_t> range_mm;  ///< per pixel (missing pixels: 0)
  std::uint16_t reflectivity = 7;
};
/// A packet in `meta`'s profile holding meta.columns_per_packet columns (missing ones invalid).
Bytes ouster_packet(const hal::lidar::OusterMetadata& meta, const std::vector<OusterColumn>& columns);

/// Small intrinsics for exact tests: `pixels` beams, 4 columns per packet, 16 per frame, 10 Hz.
hal::lidar::OusterMetadata small_ouster(std::uint32_t pixels, hal::lidar::OusterProfile profile);

/// One UDP datagram for write_pcap.
struct UdpRecord {
  Bytes payload;
  std::uint16_t dst_port = 2368;
  std::int64_t t_ns = 1'000'000'000;
  bool vlan = false;          ///< add an 802.1Q tag
  std::uint16_t ip_flags_fragment = 0;  ///< IPv4 flags + fragment offset field
  std::uint8_t protocol = 17;
};
struct PcapOptions {
  bool big_endian = false;
  bool nanoseconds = false;
};
/// Wraps each record in Ethernet II / IPv4 / UDP and writes a classic pcap file.
void write_pcap(const std::string& path, const std::vector<UdpRecord>& records, PcapOptions options = {});

/// The payloads sent to `port` in a capture (through hal::lidar::PcapReader).
std::vector<Bytes> udp_payloads(const std::string& pcap_path, std::uint16_t port);

/// Sends payloads to 127.0.0.1:port from a thread, `passes` times (0: until destroyed), one
/// every `gap_us`, the way a sensor would. Everything is allocated before the thread starts.
class UdpReplayer {
 public:
  UdpReplayer(std::vector<Bytes> payloads, std::uint16_t port, int passes, int gap_us = 200);
  ~UdpReplayer();
  UdpReplayer(const UdpReplayer&) = delete;
  UdpReplayer& operator=(const UdpReplayer&) = delete;
  /// Waits until every pass is sent (passes > 0).
  void join();

 private:
  std::vector<Bytes> payloads_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace edgepose::test::lidar
