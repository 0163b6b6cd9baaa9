// SPDX-License-Identifier: Apache-2.0
/// VelodyneDecoder: VLP-16 and HDL-32E data packets (1206 bytes, 12 firing blocks) to timed returns.
#pragma once

#include <array>

#include "edgepose/hal/lidar/packet_decoder.hpp"

namespace edgepose::hal::lidar {

enum class VelodyneModel : std::uint8_t { vlp16, hdl32e };

/// Which return of a dual-return pair (return mode 0x39) is kept.
enum class DualReturn : std::uint8_t {
  strongest,  ///< the one with the higher reflectivity (the last one on a tie)
  last,       ///< the last (farthest) return
};

/// Decodes the data packet of VLP-16 User Manual 63-9243 Rev E, section 9 ("Data Packet
/// Format", "Precision Azimuth Calculation", "Firing Timing") and HDL-32E User Manual
/// 63-9113: 12 blocks of flag 0xFFEE, azimuth (0.01 deg) and 32 channels of distance (2 mm)
/// and reflectivity; then a 4-byte time stamp (us past the hour) and the factory bytes
/// (return mode 0x37 strongest / 0x38 last / 0x39 dual, product id). The product id byte is
/// not checked: the configured model decides (some VLP-16 units report 0x21).
class VelodyneDecoder final : public PacketDecoder {
 public:
  static constexpr std::size_t kPacketBytes = 1206;
  static constexpr std::size_t kBlocks = 12;
  static constexpr std::size_t kChannelsPerBlock = 32;

  struct Config {
    VelodyneModel model = VelodyneModel::vlp16;
    DualReturn dual_return = DualReturn::strongest;
  };
  explicit VelodyneDecoder(Config config) noexcept;

  std::string_view name() const noexcept override;
  std::size_t packet_bytes() const noexcept override { return kPacketBytes; }
  std::size_t max_returns_per_packet() const noexcept override { return kBlocks * kChannelsPerBlock; }
  std::uint16_t default_port() const noexcept override { return 2368; }
  SweepCut sweep_cut() const noexcept override { return SweepCut::azimuth; }
  std::int64_t time_wrap_ns() const noexcept override { return 3600LL * 1'000'000'000LL; }

  /// See PacketDecoder::decode. Errors: truncated (size != 1206), corrupt_data (block flag
  /// not 0xFFEE, azimuth >= 36000, return mode not 0x37/0x38/0x39), invalid_argument (out too small).
  core::Result<PacketInfo> decode(std::span<const std::byte> packet, std::span<LidarReturn> out) const noexcept override;

  /// Vertical angle of laser `laser` in degrees (VLP-16: 16 lasers, HDL-32E: 32).
  double vertical_angle_deg(std::size_t laser) const noexcept;

 private:
  Config config_;
  std::size_t lasers_;             // lasers per firing sequence: 16 or 32
  std::int64_t channel_ns_;        // time between two lasers of a sequence
  std::int64_t sequence_ns_;       // time from one firing sequence to the next
  std::array<float, 32> cos_vertical_{};
  std::array<float, 32> sin_vertical_{};
};

}  // namespace edgepose::hal::lidar
