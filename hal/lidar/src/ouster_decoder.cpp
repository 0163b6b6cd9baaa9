// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/ouster_decoder.hpp"

#include <cmath>
#include <numbers>

#include "byte_order.hpp"

namespace edgepose::hal::lidar {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::size_t kPixelBytes = 12;
// LEGACY column: time stamp (8), measurement id (2), frame id (2), encoder count (4), pixels,
// status (4, 0xFFFFFFFF when valid). Pixel: range (20 bits, mm), reflectivity (16), signal, NIR.
constexpr std::size_t kLegacyColumnHeader = 16;
constexpr std::size_t kLegacyColumnFooter = 4;
constexpr std::uint32_t kLegacyRangeMask = 0xFFFFF;
// RNG19_RFL8_SIG16_NIR16: 32-byte packet header (packet type 1, frame id, ...), columns of time
// stamp (8), measurement id (2), status (2, bit 0 valid), then pixels of range (19 bits, mm),
// reflectivity (8), reserved (8), signal (16), NIR (16), reserved (16); 32-byte footer.
constexpr std::size_t kPacketHeader = 32;
constexpr std::size_t kPacketFooter = 32;
constexpr std::size_t kColumnHeader = 12;
constexpr std::uint32_t kRng19RangeMask = 0x7FFFF;
constexpr std::uint16_t kLidarPacketType = 1;
constexpr std::uint64_t kMaxTimestampNs = std::uint64_t{1} << 62;

}  // namespace

core::Result<std::unique_ptr<OusterDecoder>> OusterDecoder::create(const OusterMetadata& m) {
  if (m.pixels_per_column == 0 || m.beam_altitude_deg.size() < m.pixels_per_column ||
      m.beam_azimuth_deg.size() < m.pixels_per_column || m.columns_per_packet == 0 || m.columns_per_frame == 0 ||
      m.frames_per_second == 0) {
    return fail(make_error(Errc::invalid_config, "ouster", "intrinsics incomplete: %u pixels per column, %zu/%zu beam angles, %u columns per packet, %u per frame, %u Hz",
                           m.pixels_per_column, m.beam_altitude_deg.size(), m.beam_azimuth_deg.size(), m.columns_per_packet,
                           m.columns_per_frame, m.frames_per_second));
  }
  return std::unique_ptr<OusterDecoder>(new OusterDecoder(m));
}

OusterDecoder::OusterDecoder(const OusterMetadata& m) : meta_(m) {
  const std::size_t column_bytes = meta_.profile == OusterProfile::legacy
                                       ? kLegacyColumnHeader + kPixelBytes * meta_.pixels_per_column + kLegacyColumnFooter
                                       : kColumnHeader + kPixelBytes * meta_.pixels_per_column;
  packet_bytes_ = column_bytes * meta_.columns_per_packet +
                  (meta_.profile == OusterProfile::legacy ? 0 : kPacketHeader + kPacketFooter);
  column_period_ns_ = 1'000'000'000LL / (std::int64_t{meta_.columns_per_frame} * meta_.frames_per_second);
  beams_.resize(meta_.pixels_per_column);
  for (std::size_t i = 0; i < beams_.size(); ++i) {
    const double az = -kTwoPi * meta_.beam_azimuth_deg[i] / 360.0;
    const double alt = kTwoPi * meta_.beam_altitude_deg[i] / 360.0;
    beams_[i] = {std::cos(az), std::sin(az), std::cos(alt), std::sin(alt)};
  }
  cos_encoder_.resize(meta_.columns_per_frame);
  sin_encoder_.resize(meta_.columns_per_frame);
  for (std::size_t c = 0; c < meta_.columns_per_frame; ++c) {
    const double enc = kTwoPi * (1.0 - static_cast<double>(c) / meta_.columns_per_frame);
    cos_encoder_[c] = std::cos(enc);
    sin_encoder_[c] = std::sin(enc);
  }
}

std::string_view OusterDecoder::name() const noexcept {
  return meta_.profile == OusterProfile::legacy ? "ouster-legacy" : "ouster-rng19";
}

core::Result<PacketInfo> OusterDecoder::decode(std::span<const std::byte> packet, std::span<LidarReturn> out) const noexcept {
  if (packet.size() != packet_bytes_) {
    return fail(make_error(Errc::truncated, "ouster", "%s packet of %zu bytes, expected %zu", name().data(), packet.size(), packet_bytes_));
  }
  if (out.size() < max_returns_per_packet()) {
    return fail(make_error(Errc::invalid_argument, "ouster", "output holds %zu returns, need %zu", out.size(), max_returns_per_packet()));
  }
  const bool legacy = meta_.profile == OusterProfile::legacy;
  std::uint16_t packet_frame_id = 0;
  if (!legacy) {
    const auto type = bytes::le<std::uint16_t>(packet, 0);
    if (type != kLidarPacketType) return fail(make_error(Errc::corrupt_data, "ouster", "packet type %u, expected 1 (lidar data)", unsigned{type}));
    packet_frame_id = bytes::le<std::uint16_t>(packet, 2);
  }
  const std::size_t header = legacy ? kLegacyColumnHeader : kColumnHeader;
  const std::size_t column_bytes = header + kPixelBytes * meta_.pixels_per_column + (legacy ? kLegacyColumnFooter : 0);
  const std::size_t first_column = legacy ? 0 : kPacketHeader;
  const std::uint32_t range_mask = legacy ? kLegacyRangeMask : kRng19RangeMask;
  const double n = meta_.lidar_origin_to_beam_origin_mm;
  const auto& T = meta_.lidar_to_sensor;

  const auto column_valid = [&](std::size_t at) {
    return legacy ? bytes::le<std::uint32_t>(packet, at + column_bytes - kLegacyColumnFooter) == 0xFFFFFFFFU
                  : (bytes::le<std::uint16_t>(packet, at + 10) & 1U) != 0;
  };
  // Measurement ids are checked before anything is written, so a bad packet leaves no returns.
  for (std::size_t c = 0; c < meta_.columns_per_packet; ++c) {
    const std::size_t at = first_column + c * column_bytes;
    const bool valid = column_valid(at);
    const auto id = bytes::le<std::uint16_t>(packet, at + 8);
    if (valid && id >= meta_.columns_per_frame) {
      return fail(make_error(Errc::corrupt_data, "ouster", "column %zu: measurement id %u >= %u columns per frame", c, unsigned{id},
                             meta_.columns_per_frame));
    }
    // Boot or PTP time is far below 2^62 ns (146 years); larger stamps are garbage, and would
    // overflow the time-span arithmetic below.
    if (valid && bytes::le<std::uint64_t>(packet, at) >= kMaxTimestampNs) {
      return fail(make_error(Errc::corrupt_data, "ouster", "column %zu: time stamp beyond 2^62 ns", c));
    }
  }

  PacketInfo info;
  for (std::size_t c = 0; c < meta_.columns_per_packet; ++c) {
    const std::size_t at = first_column + c * column_bytes;
    if (!column_valid(at)) {
      ++info.invalid_columns;
      continue;
    }
    const auto t_ns = static_cast<std::int64_t>(bytes::le<std::uint64_t>(packet, at));
    const auto id = bytes::le<std::uint16_t>(packet, at + 8);
    const std::uint16_t frame_id = legacy ? bytes::le<std::uint16_t>(packet, at + 10) : packet_frame_id;
    const auto columns_after = static_cast<std::int64_t>(meta_.columns_per_packet - c);
    if (!info.timed) {
      info.timed = true;
      info.t_first_ns = t_ns - static_cast<std::int64_t>(c) * column_period_ns_;
    }
    info.t_next_ns = t_ns + columns_after * column_period_ns_;
    const double ce = cos_encoder_[id];
    const double se = sin_encoder_[id];
    const double encoder_rad = std::fmod(kTwoPi * (1.0 - static_cast<double>(id) / meta_.columns_per_frame), kTwoPi);
    for (std::size_t p = 0; p < meta_.pixels_per_column; ++p) {
      const std::size_t px = at + header + p * kPixelBytes;
      const std::uint32_t range_mm = bytes::le<std::uint32_t>(packet, px) & range_mask;
      if (range_mm == 0) {
        ++info.empty_returns;
        continue;
      }
      const unsigned reflectivity = legacy ? unsigned{bytes::le<std::uint16_t>(packet, px + 4)} : static_cast<unsigned>(packet[px + 4]);
      const Beam& b = beams_[p];
      const double r = static_cast<double>(range_mm) - n;
      // "Lidar Range to XYZ": the beam leaves from an origin n mm out along the encoder angle.
      const double xl = r * (ce * b.cos_az - se * b.sin_az) * b.cos_alt + n * ce;
      const double yl = r * (se * b.cos_az + ce * b.sin_az) * b.cos_alt + n * se;
      const double zl = r * b.sin_alt;
      LidarReturn& o = out[info.returns++];
      o.x_m = static_cast<float>((T[0] * xl + T[1] * yl + T[2] * zl + T[3]) * 1e-3);
      o.y_m = static_cast<float>((T[4] * xl + T[5] * yl + T[6] * zl + T[7]) * 1e-3);
      o.z_m = static_cast<float>((T[8] * xl + T[9] * yl + T[10] * zl + T[11]) * 1e-3);
      o.intensity = static_cast<float>(reflectivity);
      o.t_ns = t_ns;
      o.azimuth_rad = static_cast<float>(encoder_rad);
      o.ring = static_cast<std::uint16_t>(p);
      o.frame_id = frame_id;
    }
  }
  return info;
}

}  // namespace edgepose::hal::lidar
