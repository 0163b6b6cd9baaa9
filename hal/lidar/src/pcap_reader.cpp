// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/pcap_reader.hpp"

#include <algorithm>
#include <array>
#include <cerrno>

#include "byte_order.hpp"

namespace edgepose::hal::lidar {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

constexpr std::size_t kGlobalHeaderBytes = 24;
constexpr std::size_t kRecordHeaderBytes = 16;
constexpr std::size_t kIoBufferBytes = 1U << 16;
constexpr std::uint32_t kMagicMicro = 0xA1B2C3D4;
constexpr std::uint32_t kMagicNano = 0xA1B23C4D;
constexpr std::uint32_t kMagicPcapng = 0x0A0D0D0A;
constexpr std::uint32_t kLinkEthernet = 1;
constexpr std::uint16_t kEtherIpv4 = 0x0800;
constexpr std::uint16_t kEtherVlan = 0x8100;
constexpr std::uint16_t kEtherQinQ = 0x88A8;
constexpr std::uint8_t kIpProtoUdp = 17;

std::uint32_t swap32(std::uint32_t v) noexcept { return __builtin_bswap32(v); }

enum class FrameKind : std::uint8_t { udp, not_udp, fragment, malformed };

// Ethernet II (+ up to two VLAN tags) / IPv4 / UDP, from the captured bytes of one record.
FrameKind parse_frame(std::span<const std::byte> f, PcapDatagram& d) noexcept {
  std::size_t at = 12;
  if (f.size() < at + 2) return FrameKind::malformed;
  std::uint16_t type = bytes::be<std::uint16_t>(f, at);
  for (int tags = 0; (type == kEtherVlan || type == kEtherQinQ) && tags < 2; ++tags) {
    at += 4;  // TCI (2) and the next ethertype
    if (f.size() < at + 2) return FrameKind::malformed;
    type = bytes::be<std::uint16_t>(f, at);
  }
  at += 2;
  if (type != kEtherIpv4) return FrameKind::not_udp;
  const auto ip = f.subspan(at);
  if (ip.size() < 20) return FrameKind::malformed;
  const auto version = static_cast<std::uint8_t>(ip[0]) >> 4;
  const std::size_t ihl = (static_cast<std::size_t>(ip[0]) & 0x0F) * 4;
  // Some senders state a wrong IPv4 total length (the VLP-16's position packets say 1234 bytes
  // for 540): bound it by what was captured and let the UDP length decide.
  const std::size_t total = std::min<std::size_t>(bytes::be<std::uint16_t>(ip, 2), ip.size());
  if (version != 4 || ihl < 20 || total < ihl) return FrameKind::malformed;
  const std::uint16_t fragment = bytes::be<std::uint16_t>(ip, 6);
  if ((fragment & 0x3FFF) != 0) return FrameKind::fragment;  // more-fragments flag or an offset
  if (static_cast<std::uint8_t>(ip[9]) != kIpProtoUdp) return FrameKind::not_udp;
  const auto udp = ip.subspan(ihl, total - ihl);
  if (udp.size() < 8) return FrameKind::malformed;
  const std::size_t udp_length = bytes::be<std::uint16_t>(udp, 4);
  if (udp_length < 8 || udp_length > udp.size()) return FrameKind::malformed;
  d.src_ipv4 = bytes::be<std::uint32_t>(ip, 12);
  d.dst_ipv4 = bytes::be<std::uint32_t>(ip, 16);
  d.src_port = bytes::be<std::uint16_t>(udp, 0);
  d.dst_port = bytes::be<std::uint16_t>(udp, 2);
  d.payload = udp.subspan(8, udp_length - 8);
  return FrameKind::udp;
}

}  // namespace

core::Status PcapReader::open(const std::string& path) {
  path_ = path;
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (!file_) {
    const int err = errno;
    return fail(core::make_sys_error(err == ENOENT ? Errc::not_found : Errc::io_error, err, "pcap", "%s", path.c_str()));
  }
  io_buffer_ = std::make_unique<char[]>(kIoBufferBytes);
  std::setvbuf(file_.get(), io_buffer_.get(), _IOFBF, kIoBufferBytes);
  record_ = std::make_unique<std::byte[]>(kMaxRecordBytes);

  std::array<std::byte, kGlobalHeaderBytes> header{};
  const std::size_t got = std::fread(header.data(), 1, header.size(), file_.get());
  if (got != header.size()) {
    return fail(make_error(Errc::truncated, "pcap", "%s: %zu bytes, shorter than the 24-byte pcap header", path.c_str(), got));
  }
  const std::uint32_t magic = bytes::le<std::uint32_t>(header, 0);
  if (magic == kMagicPcapng) {
    return fail(make_error(Errc::unsupported, "pcap", "%s: pcapng file; convert it with 'editcap -F pcap'", path.c_str()));
  }
  if (magic == kMagicMicro || magic == kMagicNano) {
    big_endian_ = false;
  } else if (swap32(magic) == kMagicMicro || swap32(magic) == kMagicNano) {
    big_endian_ = true;
  } else {
    return fail(make_error(Errc::corrupt_data, "pcap", "%s: magic 0x%08X is not a pcap file", path.c_str(), magic));
  }
  nanoseconds_ = magic == kMagicNano || swap32(magic) == kMagicNano;
  const std::uint32_t network = big_endian_ ? bytes::be<std::uint32_t>(header, 20) : bytes::le<std::uint32_t>(header, 20);
  if ((network & 0xFFFF) != kLinkEthernet) {
    return fail(make_error(Errc::unsupported, "pcap", "%s: link type %u, only Ethernet (1) is supported", path.c_str(), network & 0xFFFF));
  }
  offset_ = kGlobalHeaderBytes;
  ended_ = false;
  stats_ = {};
  return {};
}

core::Error PcapReader::fail_at(Errc code, std::uint64_t offset, const char* what) noexcept {
  ended_ = true;
  return make_error(code, "pcap", "%s: record at offset %llu: %s", path_.c_str(), static_cast<unsigned long long>(offset), what);
}

core::Result<PcapDatagram> PcapReader::next(std::uint16_t dst_port) noexcept {
  if (!file_ || ended_) return fail(make_error(Errc::end_of_stream, "pcap", "%s: no more records", path_.c_str()));
  for (;;) {
    const std::uint64_t record_offset = offset_;
    std::array<std::byte, kRecordHeaderBytes> h{};
    const std::size_t got = std::fread(h.data(), 1, h.size(), file_.get());
    if (got == 0 && std::feof(file_.get())) {
      ended_ = true;
      return fail(make_error(Errc::end_of_stream, "pcap", "%s: end of file after %llu records", path_.c_str(),
                             static_cast<unsigned long long>(stats_.records)));
    }
    if (got != h.size()) {
      if (std::ferror(file_.get())) return fail(fail_at(Errc::io_error, record_offset, "read failed"));
      return fail(fail_at(Errc::truncated, record_offset, "file ends inside the 16-byte record header"));
    }
    const auto field = [&](std::size_t at) { return big_endian_ ? bytes::be<std::uint32_t>(h, at) : bytes::le<std::uint32_t>(h, at); };
    const std::uint32_t seconds = field(0);
    const std::uint32_t fraction = field(4);
    const std::uint32_t captured = field(8);
    if (captured > kMaxRecordBytes) {
      return fail(fail_at(Errc::corrupt_data, record_offset, "captured length beyond 262144 bytes: garbled file"));
    }
    if (std::fread(record_.get(), 1, captured, file_.get()) != captured) {
      if (std::ferror(file_.get())) return fail(fail_at(Errc::io_error, record_offset, "read failed"));
      return fail(fail_at(Errc::truncated, record_offset, "file ends inside the captured bytes"));
    }
    offset_ += kRecordHeaderBytes + captured;
    ++stats_.records;

    PcapDatagram d;
    switch (parse_frame({record_.get(), captured}, d)) {
      case FrameKind::not_udp: ++stats_.not_udp; continue;
      case FrameKind::fragment: ++stats_.fragments; continue;
      case FrameKind::malformed: ++stats_.malformed; continue;
      case FrameKind::udp: break;
    }
    if (dst_port != 0 && d.dst_port != dst_port) {
      ++stats_.other_port;
      continue;
    }
    d.t_ns = std::int64_t{seconds} * 1'000'000'000 + std::int64_t{fraction} * (nanoseconds_ ? 1 : 1000);
    d.offset = record_offset;
    ++stats_.datagrams;
    return d;
  }
}

core::Status PcapReader::rewind() noexcept {
  if (!file_) return fail(make_error(Errc::invalid_state, "pcap", "rewind() before open()"));
  if (std::fseek(file_.get(), static_cast<long>(kGlobalHeaderBytes), SEEK_SET) != 0) {
    return fail(core::make_sys_error(Errc::io_error, errno, "pcap", "%s: seek failed", path_.c_str()));
  }
  offset_ = kGlobalHeaderBytes;
  ended_ = false;
  return {};
}

}  // namespace edgepose::hal::lidar
