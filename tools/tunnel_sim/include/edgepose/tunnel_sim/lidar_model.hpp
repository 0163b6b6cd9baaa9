// SPDX-License-Identifier: Apache-2.0
/// A spinning multi-beam lidar: beam pattern, firing timing and measurement errors.
#pragma once

#include <cstdint>
#include <vector>

namespace edgepose::tunnel_sim {

/// One laser of the stack.
struct Beam {
  double elevation_rad = 0.0;
  double firing_offset_s = 0.0;  ///< delay after its column starts (lasers fire in sequence)
  std::uint16_t ring = 0;        ///< index by elevation, lowest 0 (what drivers publish)
};

/// A spinning lidar. The head turns clockwise seen from above (Velodyne), starting at the rear
/// (azimuth pi, like KITTI's cut), and fires one column of all beams every
/// sweep_period_s / columns_per_sweep seconds. Lidar frame: x forward, y left, z up.
struct LidarModel {
  std::vector<Beam> beams;
  int columns_per_sweep = 1800;
  double sweep_period_s = 0.1;
  double min_range_m = 0.5;
  double max_range_m = 100.0;
  double range_sigma_m = 0.02;       ///< Gaussian range noise
  double dropout_probability = 0.0;  ///< each return lost independently with this probability
  /// true: each ray is cast from the pose at its own firing time and reported in the lidar
  /// frame of that instant, as a real sensor does; false: the whole sweep is cast from the
  /// sweep-start pose (a perfectly deskewed sweep).
  bool motion_distortion = true;
  std::uint64_t seed = 7;            ///< picks noise and dropouts

  /// Rays per sweep (columns x beams).
  int rays_per_sweep() const noexcept { return columns_per_sweep * static_cast<int>(beams.size()); }
  /// Seconds from one column to the next.
  double column_period_s() const noexcept { return sweep_period_s / columns_per_sweep; }
};

/// Velodyne VLP-16: 16 beams -15..+15 deg in 2 deg steps, 0.2 deg azimuth steps at 10 Hz
/// (1800 columns, 28 800 rays), lasers fired 2.304 us apart in the interleaved datasheet order.
LidarModel vlp16();

/// Velodyne HDL-32E: 32 beams -30.67..+10.67 deg (4/3 deg steps), 46.08 us firing cycle
/// (2170 columns at 10 Hz, about 0.166 deg), lasers 1.152 us apart.
LidarModel hdl32();

}  // namespace edgepose::tunnel_sim
