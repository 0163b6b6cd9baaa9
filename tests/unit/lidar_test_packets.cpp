// SPDX-License-Identifier: Apache-2.0
#include "lidar_test_packets.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>

#include "edgepose/hal/lidar/pcap_reader.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>

namespace edgepose::test::lidar {

namespace {

void put_le(Bytes& b, std::size_t at, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}
void put(Bytes& b, std::size_t at, std::uint64_t v, std::size_t n, bool big) {
  for (std::size_t i = 0; i < n; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * (big ? n - 1 - i : i))) & 0xFF);
}
void append(Bytes& b, std::uint64_t v, std::size_t n, bool big) {
  b.resize(b.size() + n);
  put(b, b.size() - n, v, n, big);
}

}  // namespace

Bytes velodyne_packet(std::uint16_t azimuth0, std::uint16_t step, std::uint16_t distance, std::uint8_t refl, std::uint32_t t_us,
                      std::uint8_t mode, std::uint8_t product) {
  Bytes p(1206);
  for (std::size_t b = 0; b < 12; ++b) {
    p[b * 100] = std::byte{0xFF};
    p[b * 100 + 1] = std::byte{0xEE};
    put_le(p, b * 100 + 2, (azimuth0 + b * step) % 36000, 2);
    for (std::size_t c = 0; c < 32; ++c) set_velodyne_channel(p, b, c, distance, refl);
  }
  put_le(p, 1200, t_us, 4);
  p[1204] = std::byte{mode};
  p[1205] = std::byte{product};
  return p;
}

void set_velodyne_channel(Bytes& p, std::size_t block, std::size_t channel, std::uint16_t distance, std::uint8_t refl) {
  put_le(p, block * 100 + 4 + channel * 3, distance, 2);
  p[block * 100 + 4 + channel * 3 + 2] = std::byte{refl};
}

hal::lidar::OusterMetadata small_ouster(std::uint32_t pixels, hal::lidar::OusterProfile profile) {
  hal::lidar::OusterMetadata m;
  for (std::uint32_t i = 0; i < pixels; ++i) {
    m.beam_altitude_deg.push_back(10.0 - 5.0 * i);
    m.beam_azimuth_deg.push_back(i % 2 == 0 ? 2.0 : -2.0);
  }
  m.pixels_per_column = pixels;
  m.columns_per_packet = 4;
  m.columns_per_frame = 16;
  m.frames_per_second = 10;
  m.lidar_origin_to_beam_origin_mm = 10.0;
  m.profile = profile;
  return m;
}

Bytes ouster_packet(const hal::lidar::OusterMetadata& m, const std::vector<OusterColumn>& columns) {
  const bool legacy = m.profile == hal::lidar::OusterProfile::legacy;
  const std::size_t column_bytes = (legacy ? 16 + 4 : 12) + 12 * m.pixels_per_column;
  const std::size_t first = legacy ? 0 : 32;
  Bytes p(first + column_bytes * m.columns_per_packet + (legacy ? 0 : 32));
  if (!legacy) {
    put_le(p, 0, 1, 2);
    put_le(p, 2, columns.empty() ? 0 : columns[0].frame_id, 2);
  }
  for (std::size_t c = 0; c < columns.size() && c < m.columns_per_packet; ++c) {
    const OusterColumn& col = columns[c];
    const std::size_t at = first + c * column_bytes;
    put_le(p, at, col.t_ns, 8);
    put_le(p, at + 8, col.measurement_id, 2);
    if (legacy) {
      put_le(p, at + 10, col.frame_id, 2);
      put_le(p, at + 12, col.measurement_id * 88U, 4);
      put_le(p, at + column_bytes - 4, col.valid ? 0xFFFFFFFFU : 0U, 4);
    } else {
      put_le(p, at + 10, col.valid ? 1 : 0, 2);
    }
    const std::size_t header = legacy ? 16 : 12;
    for (std::size_t px = 0; px < col.range_mm.size() && px < m.pixels_per_column; ++px) {
      put_le(p, at + header + px * 12, col.range_mm[px], 4);
      put_le(p, at + header + px * 12 + 4, col.reflectivity, legacy ? 2 : 1);
    }
  }
  return p;
}

void write_pcap(const std::string& path, const std::vector<UdpRecord>& records, PcapOptions o) {
  Bytes f;
  append(f, o.nanoseconds ? 0xA1B23C4D : 0xA1B2C3D4, 4, o.big_endian);
  append(f, 2, 2, o.big_endian);
  append(f, 4, 2, o.big_endian);
  append(f, 0, 4, o.big_endian);
  append(f, 0, 4, o.big_endian);
  append(f, 65535, 4, o.big_endian);
  append(f, 1, 4, o.big_endian);
  for (const UdpRecord& r : records) {
    Bytes frame;
    for (int i = 0; i < 12; ++i) frame.push_back(std::byte{0x11});
    if (r.vlan) {
      append(frame, 0x8100, 2, true);
      append(frame, 42, 2, true);
    }
    append(frame, 0x0800, 2, true);
    const std::size_t udp_length = 8 + r.payload.size();
    append(frame, 0x45, 1, true);
    append(frame, 0, 1, true);
    append(frame, 20 + udp_length, 2, true);
    append(frame, 0, 2, true);
    append(frame, r.ip_flags_fragment, 2, true);
    append(frame, 64, 1, true);
    append(frame, r.protocol, 1, true);
    append(frame, 0, 2, true);
    append(frame, 0xC0A8010A, 4, true);  // 192.168.1.10
    append(frame, 0xFFFFFFFF, 4, true);
    append(frame, 2368, 2, true);
    append(frame, r.dst_port, 2, true);
    append(frame, udp_length, 2, true);
    append(frame, 0, 2, true);
    frame.insert(frame.end(), r.payload.begin(), r.payload.end());
    const std::int64_t sec = r.t_ns / 1'000'000'000;
    const std::int64_t frac = r.t_ns % 1'000'000'000;
    append(f, static_cast<std::uint64_t>(sec), 4, o.big_endian);
    append(f, static_cast<std::uint64_t>(o.nanoseconds ? frac : frac / 1000), 4, o.big_endian);
    append(f, frame.size(), 4, o.big_endian);
    append(f, frame.size(), 4, o.big_endian);
    f.insert(f.end(), frame.begin(), frame.end());
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(f.data()), static_cast<std::streamsize>(f.size()));
}

std::vector<Bytes> udp_payloads(const std::string& pcap_path, std::uint16_t port) {
  hal::lidar::PcapReader reader;
  if (!reader.open(pcap_path)) {
    std::cerr << "cannot open " << pcap_path << "\n";
    std::abort();
  }
  std::vector<Bytes> out;
  for (auto d = reader.next(port); d; d = reader.next(port)) out.emplace_back(d->payload.begin(), d->payload.end());
  return out;
}

UdpReplayer::UdpReplayer(std::vector<Bytes> payloads, std::uint16_t port, int passes, int gap_us) : payloads_(std::move(payloads)) {
  thread_ = std::thread([this, port, passes, gap_us] {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    for (int pass = 0; (passes == 0 || pass < passes) && !stop_; ++pass) {
      for (const Bytes& p : payloads_) {
        if (stop_) break;
        (void)::sendto(fd, p.data(), p.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
        std::this_thread::sleep_for(std::chrono::microseconds(gap_us));
      }
    }
    ::close(fd);
  });
}

UdpReplayer::~UdpReplayer() {
  stop_ = true;
  join();
}

void UdpReplayer::join() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace edgepose::test::lidar
