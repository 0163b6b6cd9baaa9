// SPDX-License-Identifier: Apache-2.0
// Unaligned little- and big-endian field reads from packet bytes. Private to hal/lidar.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace edgepose::hal::lidar::bytes {

/// Reads an N-byte little-endian unsigned integer at `offset` (caller checked the bounds).
template <typename T, std::size_t N = sizeof(T)>
constexpr T le(std::span<const std::byte> b, std::size_t offset) noexcept {
  T v = 0;
  for (std::size_t i = 0; i < N; ++i) v = static_cast<T>(v | (static_cast<T>(b[offset + i]) << (8 * i)));
  return v;
}

/// Reads an N-byte big-endian (network order) unsigned integer at `offset`.
template <typename T, std::size_t N = sizeof(T)>
constexpr T be(std::span<const std::byte> b, std::size_t offset) noexcept {
  T v = 0;
  for (std::size_t i = 0; i < N; ++i) v = static_cast<T>((v << 8) | static_cast<T>(b[offset + i]));
  return v;
}

}  // namespace edgepose::hal::lidar::bytes
