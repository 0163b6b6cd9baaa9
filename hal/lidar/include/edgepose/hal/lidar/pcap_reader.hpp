// SPDX-License-Identifier: Apache-2.0
/// PcapReader: UDP datagrams from a classic libpcap capture file (Ethernet, 802.1Q, IPv4), no libpcap needed.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::lidar {

/// One UDP datagram of a capture; the payload is valid until the next call on the reader.
struct PcapDatagram {
  std::span<const std::byte> payload;
  std::uint32_t src_ipv4 = 0;  ///< host byte order
  std::uint32_t dst_ipv4 = 0;
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::int64_t t_ns = 0;       ///< capture time, ns since the Unix epoch
  std::uint64_t offset = 0;    ///< file offset of the record
};

/// Records read and what was skipped, by reason.
struct PcapStats {
  std::uint64_t records = 0;
  std::uint64_t datagrams = 0;   ///< UDP datagrams handed out
  std::uint64_t other_port = 0;  ///< UDP to another destination port
  std::uint64_t not_udp = 0;     ///< not IPv4/UDP (ARP, IPv6, TCP, ...)
  std::uint64_t fragments = 0;   ///< IPv4 fragments (not reassembled)
  std::uint64_t malformed = 0;   ///< frames too short for their headers, or cut by the capture's snap length
};

/// Reads the classic pcap format (https://www.tcpdump.org/manpages/pcap-savefile.5.html):
/// a 24-byte global header in either byte order with microsecond (0xA1B2C3D4) or nanosecond
/// (0xA1B23C4D) stamps, then records of a 16-byte header and the captured bytes. Link type 1
/// (Ethernet II, with up to two 802.1Q/802.1ad tags), IPv4, UDP. Checksums are not checked.
/// open() allocates the record buffer; next() and rewind() never allocate.
class PcapReader {
 public:
  static constexpr std::size_t kMaxRecordBytes = 262144;  ///< libpcap's largest snap length

  /// Errors: not_found, io_error, truncated (shorter than the global header), corrupt_data (not a
  /// pcap magic number), unsupported (pcapng, or a link type other than Ethernet). Details name
  /// the file.
  core::Status open(const std::string& path);

  /// The next UDP datagram sent to `dst_port` (0: any port); other records are skipped and
  /// counted. Errors: end_of_stream (no more records), truncated (the file ends inside a record),
  /// corrupt_data (a record longer than kMaxRecordBytes: the file is garbled), io_error. Details
  /// name the file and the record's offset. After an error the reader stays at end of stream.
  core::Result<PcapDatagram> next(std::uint16_t dst_port) noexcept;

  /// Back to the first record (for looping). Errors: io_error (seek failed), invalid_state (not open).
  core::Status rewind() noexcept;

  const PcapStats& stats() const noexcept { return stats_; }

 private:
  struct FileClose {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  core::Error fail_at(core::Errc code, std::uint64_t offset, const char* what) noexcept;

  std::string path_;
  std::unique_ptr<std::FILE, FileClose> file_;
  std::unique_ptr<char[]> io_buffer_;  // the FILE's buffer, ours so reading never allocates
  std::unique_ptr<std::byte[]> record_;
  bool big_endian_ = false;
  bool nanoseconds_ = false;
  bool ended_ = false;
  std::uint64_t offset_ = 0;
  PcapStats stats_;
};

}  // namespace edgepose::hal::lidar
