// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/velodyne_decoder.hpp"

#include <cmath>
#include <numbers>

#include "byte_order.hpp"

namespace edgepose::hal::lidar {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

constexpr std::size_t kBlockBytes = 100;     // flag (2) + azimuth (2) + 32 x (distance 2, reflectivity 1)
constexpr std::size_t kTimestampOffset = 1200;
constexpr std::size_t kReturnModeOffset = 1204;
constexpr std::uint16_t kBlockFlag = 0xEEFF;  // bytes 0xFF 0xEE read little-endian
constexpr std::uint16_t kAzimuthUnits = 36000;  // 0.01 degree
constexpr float kMetresPerDistanceUnit = 0.002f;
constexpr std::uint8_t kModeStrongest = 0x37;
constexpr std::uint8_t kModeLast = 0x38;
constexpr std::uint8_t kModeDual = 0x39;

// VLP-16 manual, Table 9-1 (laser id -> vertical angle).
constexpr std::array<double, 16> kVlp16VerticalDeg = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};
// HDL-32E manual, Table "Laser ID and vertical angle".
constexpr std::array<double, 32> kHdl32VerticalDeg = {
    -30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33, -25.33, -4.00, -24.00,
    -2.67,  -22.67, -1.33, -21.33, 0.00,  -20.00, 1.33,  -18.67, 2.67,  -17.33, 4.00,
    -16.00, 5.33,  -14.67, 6.67,  -13.33, 8.00,  -12.00, 9.33,  -10.67, 10.67};

struct Channel {
  std::uint16_t distance;
  std::uint8_t reflectivity;
};

Channel channel_at(std::span<const std::byte> packet, std::size_t block, std::size_t channel) noexcept {
  const std::size_t at = block * kBlockBytes + 4 + channel * 3;
  return {bytes::le<std::uint16_t>(packet, at), static_cast<std::uint8_t>(packet[at + 2])};
}

std::uint16_t azimuth_at(std::span<const std::byte> packet, std::size_t block) noexcept {
  return bytes::le<std::uint16_t>(packet, block * kBlockBytes + 2);
}

}  // namespace

VelodyneDecoder::VelodyneDecoder(Config config) noexcept : config_(config) {
  const bool vlp16 = config_.model == VelodyneModel::vlp16;
  lasers_ = vlp16 ? 16 : 32;
  // VLP-16 manual 9.5 "Firing Timing": 2.304 us per laser, 55.296 us per firing sequence, two
  // sequences per block. HDL-32E manual: 1.152 us per laser, one 46.080 us sequence per block.
  channel_ns_ = vlp16 ? 2304 : 1152;
  sequence_ns_ = vlp16 ? 55296 : 46080;
  for (std::size_t i = 0; i < lasers_; ++i) {
    const double w = vertical_angle_deg(i) * std::numbers::pi / 180.0;
    cos_vertical_[i] = static_cast<float>(std::cos(w));
    sin_vertical_[i] = static_cast<float>(std::sin(w));
  }
}

std::string_view VelodyneDecoder::name() const noexcept {
  return config_.model == VelodyneModel::vlp16 ? "velodyne-vlp16" : "velodyne-hdl32e";
}

double VelodyneDecoder::vertical_angle_deg(std::size_t laser) const noexcept {
  if (config_.model == VelodyneModel::vlp16) return laser < kVlp16VerticalDeg.size() ? kVlp16VerticalDeg[laser] : 0.0;
  return laser < kHdl32VerticalDeg.size() ? kHdl32VerticalDeg[laser] : 0.0;
}

core::Result<PacketInfo> VelodyneDecoder::decode(std::span<const std::byte> packet, std::span<LidarReturn> out) const noexcept {
  if (packet.size() != kPacketBytes) {
    return fail(make_error(Errc::truncated, "velodyne", "%s packet of %zu bytes, expected %zu", name().data(), packet.size(),
                           kPacketBytes));
  }
  if (out.size() < max_returns_per_packet()) {
    return fail(make_error(Errc::invalid_argument, "velodyne", "output holds %zu returns, need %zu", out.size(),
                           max_returns_per_packet()));
  }
  const auto mode = static_cast<std::uint8_t>(packet[kReturnModeOffset]);
  if (mode != kModeStrongest && mode != kModeLast && mode != kModeDual) {
    return fail(make_error(Errc::corrupt_data, "velodyne", "unknown return mode 0x%02X", unsigned{mode}));
  }
  for (std::size_t b = 0; b < kBlocks; ++b) {
    if (bytes::le<std::uint16_t>(packet, b * kBlockBytes) != kBlockFlag) {
      return fail(make_error(Errc::corrupt_data, "velodyne", "block %zu: flag is not 0xFFEE", b));
    }
    if (azimuth_at(packet, b) >= kAzimuthUnits) {
      return fail(make_error(Errc::corrupt_data, "velodyne", "block %zu: azimuth %u >= 36000", b, unsigned{azimuth_at(packet, b)}));
    }
  }

  // Dual mode (manual 9.3.2): blocks come in pairs fired together, the even one holding the last
  // return and the odd one the strongest (the second strongest when the last is the strongest).
  const bool dual = mode == kModeDual;
  const std::size_t step = dual ? 2 : 1;
  const std::size_t sequences = kChannelsPerBlock / lasers_;
  const std::int64_t block_ns = static_cast<std::int64_t>(sequences) * sequence_ns_;
  const std::int64_t t_packet_ns = std::int64_t{bytes::le<std::uint32_t>(packet, kTimestampOffset)} * 1000;

  PacketInfo info;
  info.timed = true;
  info.t_first_ns = t_packet_ns;
  info.t_next_ns = t_packet_ns + static_cast<std::int64_t>(kBlocks / step) * block_ns;
  for (std::size_t b = 0; b < kBlocks; b += step) {
    const std::int64_t firing = static_cast<std::int64_t>(b / step);
    // Precision azimuth (manual 9.5): interpolate between this firing's azimuth and the next
    // one's; the last firing of a packet uses the gap before it.
    const int here = azimuth_at(packet, b);
    const int gap = b + step < kBlocks ? (azimuth_at(packet, b + step) - here + kAzimuthUnits) % kAzimuthUnits
                                       : (here - azimuth_at(packet, b - step) + kAzimuthUnits) % kAzimuthUnits;
    for (std::size_t k = 0; k < kChannelsPerBlock; ++k) {
      Channel c = channel_at(packet, b, k);
      if (dual) {
        const Channel strongest = channel_at(packet, b + 1, k);
        const bool keep_odd = config_.dual_return == DualReturn::strongest && strongest.reflectivity > c.reflectivity;
        const Channel other = keep_odd ? c : strongest;
        if (keep_odd) c = strongest;
        if (other.distance != 0) ++info.discarded_returns;
      }
      if (c.distance == 0) {
        ++info.empty_returns;
        continue;
      }
      const std::size_t laser = k % lasers_;
      const std::int64_t offset_ns = static_cast<std::int64_t>(k / lasers_) * sequence_ns_ + static_cast<std::int64_t>(laser) * channel_ns_;
      const double azimuth_cdeg = here + gap * static_cast<double>(offset_ns) / static_cast<double>(block_ns);
      const double alpha = std::fmod(azimuth_cdeg, double{kAzimuthUnits}) * (std::numbers::pi / 18000.0);
      const float r = static_cast<float>(c.distance) * kMetresPerDistanceUnit;
      const float horizontal = r * cos_vertical_[laser];
      // Manual 9.1 (Figure 9-1): X = R cos(w) sin(a), Y = R cos(w) cos(a), Z = R sin(w).
      LidarReturn& p = out[info.returns++];
      p.x_m = horizontal * static_cast<float>(std::sin(alpha));
      p.y_m = horizontal * static_cast<float>(std::cos(alpha));
      p.z_m = r * sin_vertical_[laser];
      p.intensity = c.reflectivity;
      p.t_ns = t_packet_ns + firing * block_ns + offset_ns;
      p.azimuth_rad = static_cast<float>(alpha);
      p.ring = static_cast<std::uint16_t>(laser);
      p.frame_id = 0;
    }
  }
  return info;
}

}  // namespace edgepose::hal::lidar
