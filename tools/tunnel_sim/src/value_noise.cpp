// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/value_noise.hpp"

#include <cmath>

#include "edgepose/tunnel_sim/hash_random.hpp"

namespace edgepose::tunnel_sim {

namespace {
constexpr double kFineOctaveScale = 3.1;  // not an integer, so the octaves' lattices never align
constexpr double kFineOctaveWeight = 0.35;

double smoothstep(double x) noexcept { return x * x * (3.0 - 2.0 * x); }

double lattice_value(std::uint64_t seed, std::int64_t i, std::int64_t j, std::int64_t k) noexcept {
  const std::uint64_t h = hash_keys(seed, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j),
                                    static_cast<std::uint64_t>(k));
  return 2.0 * unit_from_hash(h) - 1.0;
}
}  // namespace

ValueNoise::ValueNoise(double cell_m, std::uint64_t seed) noexcept
    : inv_cell_(cell_m > 0.0 ? 1.0 / cell_m : 1.0), seed_(seed) {}

double ValueNoise::octave(const Eigen::Vector3d& q, std::uint64_t seed) const noexcept {
  const double fx = std::floor(q.x());
  const double fy = std::floor(q.y());
  const double fz = std::floor(q.z());
  const auto i = static_cast<std::int64_t>(fx);
  const auto j = static_cast<std::int64_t>(fy);
  const auto k = static_cast<std::int64_t>(fz);
  const double wx = smoothstep(q.x() - fx);
  const double wy = smoothstep(q.y() - fy);
  const double wz = smoothstep(q.z() - fz);
  double corners[2][2][2];
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      for (int c = 0; c < 2; ++c) corners[a][b][c] = lattice_value(seed, i + a, j + b, k + c);
    }
  }
  const auto lerp = [](double x0, double x1, double w) { return x0 + (x1 - x0) * w; };
  const double y0 = lerp(lerp(corners[0][0][0], corners[1][0][0], wx), lerp(corners[0][1][0], corners[1][1][0], wx), wy);
  const double y1 = lerp(lerp(corners[0][0][1], corners[1][0][1], wx), lerp(corners[0][1][1], corners[1][1][1], wx), wy);
  return lerp(y0, y1, wz);
}

double ValueNoise::at(const Eigen::Vector3d& p_m) const noexcept {
  const Eigen::Vector3d q = p_m * inv_cell_;
  const double v = octave(q, seed_) + kFineOctaveWeight * octave(q * kFineOctaveScale, seed_ + 1);
  return v / (1.0 + kFineOctaveWeight);
}

}  // namespace edgepose::tunnel_sim
