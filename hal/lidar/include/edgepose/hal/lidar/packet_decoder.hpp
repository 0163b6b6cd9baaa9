// SPDX-License-Identifier: Apache-2.0
/// PacketDecoder: turns one lidar UDP payload into timed 3D returns; Velodyne and Ouster implement it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::lidar {

/// One echo of one laser firing, in the sensor frame, with the sensor's time of the firing.
struct LidarReturn {
  float x_m = 0;
  float y_m = 0;
  float z_m = 0;
  float intensity = 0;      ///< reflectivity in sensor units
  std::int64_t t_ns = 0;    ///< sensor time of the firing (Velodyne: ns past the hour)
  float azimuth_rad = 0;    ///< [0, 2*pi): direction of the firing, for cutting sweeps at an angle
  std::uint16_t ring = 0;   ///< laser id (Velodyne) or beam index (Ouster, 0 = top beam)
  std::uint16_t frame_id = 0;  ///< the sensor's frame counter (Ouster); 0 where the sensor has none
};

/// How a decoder's stream is cut into sweeps.
enum class SweepCut : std::uint8_t {
  azimuth,   ///< when the firing azimuth passes the cut angle (Velodyne)
  frame_id,  ///< when the sensor's frame counter changes (Ouster)
};

/// What one packet held besides its returns: its time span (for gap detection) and what was skipped.
struct PacketInfo {
  std::size_t returns = 0;          ///< returns written to the output span
  bool timed = false;               ///< false when no column of the packet was valid (no time span)
  std::int64_t t_first_ns = 0;      ///< time of the packet's first firing
  std::int64_t t_next_ns = 0;       ///< when the next packet's first firing is due
  std::uint32_t empty_returns = 0;  ///< zero range (no echo): not returned
  std::uint32_t discarded_returns = 0;  ///< dual-return mode: the return of each pair not kept
  std::uint32_t invalid_columns = 0;    ///< columns the sensor flagged invalid (Ouster status)
};

/// Decodes one packet type. Implementations are pure: decode() allocates nothing, throws
/// nothing, keeps no state between packets and never reads outside the given bytes.
class PacketDecoder {
 public:
  virtual ~PacketDecoder() = default;
  PacketDecoder() = default;
  PacketDecoder(const PacketDecoder&) = delete;
  PacketDecoder& operator=(const PacketDecoder&) = delete;

  /// "velodyne-vlp16", "velodyne-hdl32e", "ouster-legacy", "ouster-rng19".
  virtual std::string_view name() const noexcept = 0;
  /// Exact payload size this decoder accepts, in bytes.
  virtual std::size_t packet_bytes() const noexcept = 0;
  /// Most returns one packet yields: the size `out` must have.
  virtual std::size_t max_returns_per_packet() const noexcept = 0;
  /// The UDP port this sensor sends its data packets to by default.
  virtual std::uint16_t default_port() const noexcept = 0;
  virtual SweepCut sweep_cut() const noexcept = 0;
  /// Period after which the sensor's time stamps wrap (Velodyne: one hour); 0 when they never do.
  virtual std::int64_t time_wrap_ns() const noexcept = 0;

  /// Decodes `packet` into `out` (which holds max_returns_per_packet()). Zero-range returns are
  /// skipped and counted, never returned.
  /// Errors: truncated (payload of another size than packet_bytes()), corrupt_data (bad block
  /// flag, azimuth or measurement id out of range, unknown return mode or packet type),
  /// invalid_argument (`out` too small). On error nothing in `out` is meaningful.
  virtual core::Result<PacketInfo> decode(std::span<const std::byte> packet, std::span<LidarReturn> out) const noexcept = 0;
};

}  // namespace edgepose::hal::lidar
