// SPDX-License-Identifier: Apache-2.0
/// Deterministic 3D value noise, the displacement field of rough rock walls.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace edgepose::tunnel_sim {

/// Smooth pseudo-random scalar field in [-1, 1]: random values on an integer lattice, blended
/// with a C1 smoothstep (Perlin 1985 "value noise"), two octaves so walls have both
/// metre-scale bulges and decimetre-scale knobs.
class ValueNoise {
 public:
  /// `cell_m` is the lattice spacing of the coarse octave; `seed` picks the field.
  ValueNoise(double cell_m, std::uint64_t seed) noexcept;

  /// Field value at a world point, in [-1, 1].
  double at(const Eigen::Vector3d& p_m) const noexcept;

 private:
  double octave(const Eigen::Vector3d& q, std::uint64_t seed) const noexcept;

  double inv_cell_ = 1.0;
  std::uint64_t seed_ = 0;
};

}  // namespace edgepose::tunnel_sim
