// SPDX-License-Identifier: Apache-2.0
/// PcapScanSource: replays a lidar packet capture (.pcap) through a decoder as a ScanSource.
#pragma once

#include <optional>
#include <string>

#include "edgepose/hal/lidar/packet_scan_source.hpp"
#include "edgepose/hal/lidar/pcap_reader.hpp"

namespace edgepose::hal::lidar {

/// Plays the UDP payloads sent to one port of a capture, as fast as acquired or at the pace
/// they were recorded. Each pass over the file ends its last (partial) sweep; with passes > 1
/// the file plays again, then acquire() gives end_of_stream. A capture cut short ends the
/// stream after reporting its error once.
class PcapScanSource final : public PacketScanSource {
 public:
  enum class Pace : std::uint8_t {
    as_fast_as_possible,
    recorded,  ///< each packet when its capture time, relative to the pass's first packet, comes
  };
  struct Config : PacketSourceOptions {
    std::string path;
    std::optional<std::uint16_t> port;  ///< destination port; nullopt: the decoder's (2368, 7502); 0: any
    std::uint32_t passes = 1;           ///< times the file is played; 0: loop forever
    Pace pace = Pace::as_fast_as_possible;
  };
  explicit PcapScanSource(Config config) : PacketScanSource(config), config_(std::move(config)) {}

  std::string_view backend() const noexcept override { return "pcap"; }
  /// What the capture held besides the data packets (other ports, non-UDP, fragments).
  const PcapStats& pcap_stats() const noexcept { return reader_.stats(); }

 private:
  core::Status configure_transport(const PacketDecoder& decoder) override;
  core::Status start_transport() override;
  core::Result<Read> next_packet(std::int64_t deadline_ns) noexcept override;

  Config config_;
  PcapReader reader_;
  std::uint16_t port_ = 0;
  std::optional<PcapDatagram> pending_;  // read, not yet due (recorded pace)
  std::uint32_t passes_done_ = 0;
  std::optional<std::int64_t> pass_t0_ns_;  // capture time of the pass's first packet
  std::int64_t pass_host0_ns_ = 0;
};

}  // namespace edgepose::hal::lidar
