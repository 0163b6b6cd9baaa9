// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/lidar_model.hpp"

#include <cmath>

namespace edgepose::tunnel_sim {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}  // namespace

LidarModel vlp16() {
  constexpr double kLaserSpacingS = 2.304e-6;
  LidarModel m;
  m.columns_per_sweep = 1800;
  // Datasheet firing order: laser id k points at -15 + k deg (even k) or k deg (odd k).
  for (int k = 0; k < 16; ++k) {
    const int elevation_deg = k % 2 == 0 ? -15 + k : k;
    m.beams.push_back(Beam{elevation_deg * kDegToRad, k * kLaserSpacingS,
                           static_cast<std::uint16_t>((elevation_deg + 15) / 2)});
  }
  return m;
}

LidarModel hdl32() {
  constexpr double kLaserSpacingS = 1.152e-6;
  constexpr double kCycleS = 46.08e-6;
  constexpr double kLowestDeg = -30.67;
  constexpr double kStepDeg = (10.67 - kLowestDeg) / 31.0;
  LidarModel m;
  m.columns_per_sweep = static_cast<int>(std::lround(m.sweep_period_s / kCycleS));
  // Fired bottom to top here; the real interleaving only reorders offsets within 37 us.
  for (int k = 0; k < 32; ++k) {
    m.beams.push_back(Beam{(kLowestDeg + k * kStepDeg) * kDegToRad, k * kLaserSpacingS, static_cast<std::uint16_t>(k)});
  }
  return m;
}

}  // namespace edgepose::tunnel_sim
