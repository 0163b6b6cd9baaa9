// SPDX-License-Identifier: Apache-2.0
/// Private vocabulary shared by the point-cloud parsers: scalar types, field roles, the point sink.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "edgepose/core/result.hpp"
#include "edgepose/core/views.hpp"
#include "edgepose/hal/replay/point_cloud_file.hpp"

namespace edgepose::hal::replay::detail {

/// Numeric types that PCD (TYPE + SIZE) and PLY (property type names) can declare.
enum class ScalarType : std::uint8_t { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

constexpr std::size_t scalar_size(ScalarType type) noexcept {
  switch (type) {
    case ScalarType::i8:
    case ScalarType::u8: return 1;
    case ScalarType::i16:
    case ScalarType::u16: return 2;
    case ScalarType::i32:
    case ScalarType::u32:
    case ScalarType::f32: return 4;
    case ScalarType::i64:
    case ScalarType::u64:
    case ScalarType::f64: return 8;
  }
  return 0;
}

constexpr bool is_float(ScalarType type) noexcept {
  return type == ScalarType::f32 || type == ScalarType::f64;
}

constexpr bool is_unsigned(ScalarType type) noexcept {
  return type == ScalarType::u8 || type == ScalarType::u16 || type == ScalarType::u32 ||
         type == ScalarType::u64;
}

/// Reads one unaligned scalar stored in the given byte order and widens it to double.
double load_scalar(const std::byte* at, ScalarType type, bool big_endian) noexcept;

/// What a file field means to a core::Point; everything else in a file is skipped.
enum class Role : std::uint8_t { x, y, z, intensity, time, ring, none };
inline constexpr std::size_t kRoleCount = 6;  ///< roles before `none`

/// The role of a field or property name (see point_cloud_file.hpp for the accepted names).
Role role_from_name(std::string_view name) noexcept;

/// Factor from the file's time unit to seconds: Ouster writes "t" as unsigned nanoseconds.
double time_scale_to_s(std::string_view name, ScalarType type) noexcept;

/// One point's values by role, in file units (time already in seconds).
using RoleValues = std::array<double, kRoleCount>;

/// Applies the overflow and NaN policy while points stream in: finite points go to `out`
/// until it is full, the rest are counted, never stored.
class PointSink {
 public:
  PointSink(std::span<core::Point> out, CloudParseResult& result) noexcept
      : out_(out), result_(result) {}

  void add(const RoleValues& values) noexcept;

 private:
  std::span<core::Point> out_;
  CloudParseResult& result_;
};

/// PointFields bits for the roles a file carries (x, y and z are checked by the caller).
std::uint8_t fields_from_roles(const std::array<bool, kRoleCount>& present) noexcept;

core::Result<CloudParseResult> parse_kitti_bin(std::span<const std::byte> bytes,
                                               std::span<core::Point> out, const char* path) noexcept;

core::Result<CloudParseResult> parse_pcd(std::span<const std::byte> bytes, std::span<core::Point> out,
                                         std::span<std::byte> scratch, const char* path) noexcept;

core::Result<CloudParseResult> parse_ply(std::span<const std::byte> bytes, std::span<core::Point> out,
                                         const char* path) noexcept;

}  // namespace edgepose::hal::replay::detail
