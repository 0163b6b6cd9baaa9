// SPDX-License-Identifier: Apache-2.0
/// OusterDecoder: OS-0/1/2 lidar data packets (LEGACY and RNG19_RFL8_SIG16_NIR16) to timed 3D returns.
#pragma once

#include <memory>
#include <vector>

#include "edgepose/hal/lidar/ouster_metadata.hpp"
#include "edgepose/hal/lidar/packet_decoder.hpp"

namespace edgepose::hal::lidar {

/// Applies the sensor model of the Ouster Sensor Firmware User Manual ("Lidar Range to XYZ"):
///   theta_enc = 2 pi (1 - measurement_id / columns_per_frame), theta_az = -2 pi azimuth_deg / 360,
///   phi = 2 pi altitude_deg / 360, n = lidar_origin_to_beam_origin_mm,
///   x = (r - n) cos(theta_enc + theta_az) cos(phi) + n cos(theta_enc),
///   y = (r - n) sin(theta_enc + theta_az) cos(phi) + n sin(theta_enc),  z = (r - n) sin(phi),
/// then lidar_to_sensor. Time of a return: its column's time stamp (ns); ring: the beam index.
class OusterDecoder final : public PacketDecoder {
 public:
  /// Precomputes the per-beam and per-column trigonometry. Allocates (configure-time).
  /// Errors: invalid_config (no beams, beam tables shorter than pixels_per_column, zero columns
  /// per packet or per frame, frames_per_second 0).
  static core::Result<std::unique_ptr<OusterDecoder>> create(const OusterMetadata& metadata);

  std::string_view name() const noexcept override;
  std::size_t packet_bytes() const noexcept override { return packet_bytes_; }
  std::size_t max_returns_per_packet() const noexcept override {
    return std::size_t{meta_.columns_per_packet} * meta_.pixels_per_column;
  }
  std::uint16_t default_port() const noexcept override { return 7502; }
  SweepCut sweep_cut() const noexcept override { return SweepCut::frame_id; }
  std::int64_t time_wrap_ns() const noexcept override { return 0; }

  /// See PacketDecoder::decode. Columns flagged invalid are skipped and counted. Errors:
  /// truncated (payload size differs from the profile's), corrupt_data (packet type not 1,
  /// measurement id >= columns_per_frame, time stamp >= 2^62 ns), invalid_argument (out too small).
  core::Result<PacketInfo> decode(std::span<const std::byte> packet, std::span<LidarReturn> out) const noexcept override;

 private:
  explicit OusterDecoder(const OusterMetadata& metadata);

  struct Beam {
    double cos_az, sin_az;    // of theta_az
    double cos_alt, sin_alt;  // of phi
  };
  OusterMetadata meta_;
  std::size_t packet_bytes_ = 0;
  std::int64_t column_period_ns_ = 0;
  std::vector<Beam> beams_;
  std::vector<double> cos_encoder_, sin_encoder_;  // of theta_enc, per measurement id
};

}  // namespace edgepose::hal::lidar
