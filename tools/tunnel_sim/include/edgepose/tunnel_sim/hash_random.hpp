// SPDX-License-Identifier: Apache-2.0
/// Counter-based random numbers: each value is a pure hash of (seed, keys), so any sweep or ray
/// can be generated alone, in any order, with the same result on every platform.
#pragma once

#include <cmath>
#include <cstdint>

namespace edgepose::tunnel_sim {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// Hash of a seed and up to three keys; distinct key tuples give independent streams.
constexpr std::uint64_t hash_keys(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                                  std::uint64_t c = 0) noexcept {
  return mix64(mix64(mix64(mix64(seed) ^ a) ^ b) ^ c);
}

/// Uniform double in [0, 1) from the top 53 bits of a hash.
constexpr double unit_from_hash(std::uint64_t h) noexcept {
  return static_cast<double>(h >> 11U) * (1.0 / 9007199254740992.0);
}

/// A small stream of uniforms and normals drawn from one hashed counter. std::normal_distribution
/// is not used because its algorithm differs between standard libraries.
class HashRandom {
 public:
  HashRandom(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) noexcept
      : state_(hash_keys(seed, a, b)) {}

  /// Uniform in [0, 1).
  double uniform() noexcept { return unit_from_hash(mix64(state_++)); }

  /// Standard normal by Box-Muller (one of the pair; the other is discarded for simplicity).
  double normal() noexcept {
    constexpr double kTwoPi = 6.283185307179586;
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace edgepose::tunnel_sim
