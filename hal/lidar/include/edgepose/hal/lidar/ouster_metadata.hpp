// SPDX-License-Identifier: Apache-2.0
/// OusterMetadata: the sensor intrinsics an Ouster decoder needs, read from the sensor's metadata JSON.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::lidar {

/// Lidar data packet layouts (Ouster Sensor Firmware User Manual, "Lidar Data Format").
enum class OusterProfile : std::uint8_t {
  legacy,                  ///< per column: stamp, measurement id, frame id, encoder, pixels, status
  rng19_rfl8_sig16_nir16,  ///< packet header with frame id; per column: stamp, measurement id, status
};

/// What the sensor's metadata (GET /api/v1/sensor/metadata, or the .json beside a capture) says.
struct OusterMetadata {
  std::vector<double> beam_altitude_deg;  ///< per beam, beam 0 at the top
  std::vector<double> beam_azimuth_deg;   ///< per beam, offset from the column's encoder angle
  /// Distance from the lidar origin to the beams' origin. Metadata older than firmware 1.14 has
  /// no such field; 12.163 mm is the OS-1 value the manual gives for those.
  double lidar_origin_to_beam_origin_mm = 12.163;
  /// Row-major 4x4 lidar -> sensor frame transform (translation in mm); identity when the
  /// metadata has none, so points stay in the lidar frame.
  std::array<double, 16> lidar_to_sensor{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  std::uint32_t columns_per_packet = 16;  ///< legacy firmware always sends 16
  std::uint32_t pixels_per_column = 0;    ///< defaults to the number of beams
  std::uint32_t columns_per_frame = 0;    ///< defaults to the lidar mode's width
  std::uint32_t frames_per_second = 0;    ///< from lidar_mode ("1024x10" -> 10)
  OusterProfile profile = OusterProfile::legacy;
};

/// Parses metadata JSON text; `source` names it in errors. Reads the flat layout of firmware
/// 1.x/2.x (beam_altitude_angles, data_format.*, lidar_mode, udp_profile_lidar at top level or in
/// data_format / config_params) and the nested one of 3.x (beam_intrinsics, lidar_data_format,
/// config_params). Allocates (configure-time only).
/// Errors: corrupt_data (not JSON), invalid_config (a field missing, of the wrong type, out of
/// range, or beam tables of different lengths), unsupported (a UDP profile other than LEGACY and
/// RNG19_RFL8_SIG16_NIR16). Details name `source` and the field.
core::Result<OusterMetadata> parse_ouster_metadata(std::string_view json_text, const char* source);

/// Reads and parses a metadata file. Errors: not_found, io_error, plus parse_ouster_metadata's.
core::Result<OusterMetadata> load_ouster_metadata(const std::string& path);

}  // namespace edgepose::hal::lidar
