// SPDX-License-Identifier: Apache-2.0
/// Point-cloud format names and dispatch, plus the helpers every format parser shares.
#include "edgepose/hal/replay/point_cloud_file.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "cloud_formats.hpp"

namespace edgepose::hal::replay {

namespace {

constexpr char ascii_lower(char c) noexcept { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ascii_lower(a[i]) != ascii_lower(b[i])) return false;
  }
  return true;
}

template <typename T>
T load_raw(const std::byte* at, bool big_endian) noexcept {
  std::array<std::byte, sizeof(T)> raw;
  std::memcpy(raw.data(), at, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, raw.data(), sizeof(T));
  return value;
}

}  // namespace

std::string_view to_string(CloudFormat format) noexcept {
  switch (format) {
    case CloudFormat::kitti_bin: return "kitti";
    case CloudFormat::pcd: return "pcd";
    case CloudFormat::ply: return "ply";
  }
  return "unknown";
}

std::optional<CloudFormat> parse_cloud_format(std::string_view name) noexcept {
  if (name == "kitti") return CloudFormat::kitti_bin;
  if (name == "pcd") return CloudFormat::pcd;
  if (name == "ply") return CloudFormat::ply;
  return std::nullopt;
}

std::optional<CloudFormat> cloud_format_from_path(std::string_view path) noexcept {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return std::nullopt;
  const std::string_view ext = path.substr(dot + 1);
  if (iequals(ext, "bin")) return CloudFormat::kitti_bin;
  if (iequals(ext, "pcd")) return CloudFormat::pcd;
  if (iequals(ext, "ply")) return CloudFormat::ply;
  return std::nullopt;
}

core::Result<CloudParseResult> parse_point_cloud(CloudFormat format, std::span<const std::byte> bytes,
                                                 std::span<core::Point> out, std::span<std::byte> scratch,
                                                 const char* path) noexcept {
  if (path == nullptr) path = "<memory>";
  switch (format) {
    case CloudFormat::kitti_bin: return detail::parse_kitti_bin(bytes, out, path);
    case CloudFormat::pcd: return detail::parse_pcd(bytes, out, scratch, path);
    case CloudFormat::ply: return detail::parse_ply(bytes, out, path);
  }
  return core::fail(core::make_error(core::Errc::invalid_argument, "point_cloud_file",
                                     "%s: unknown cloud format %d", path, static_cast<int>(format)));
}

namespace detail {

double load_scalar(const std::byte* at, ScalarType type, bool big_endian) noexcept {
  switch (type) {
    case ScalarType::i8: return load_raw<std::int8_t>(at, big_endian);
    case ScalarType::u8: return load_raw<std::uint8_t>(at, big_endian);
    case ScalarType::i16: return load_raw<std::int16_t>(at, big_endian);
    case ScalarType::u16: return load_raw<std::uint16_t>(at, big_endian);
    case ScalarType::i32: return load_raw<std::int32_t>(at, big_endian);
    case ScalarType::u32: return load_raw<std::uint32_t>(at, big_endian);
    case ScalarType::i64: return static_cast<double>(load_raw<std::int64_t>(at, big_endian));
    case ScalarType::u64: return static_cast<double>(load_raw<std::uint64_t>(at, big_endian));
    case ScalarType::f32: return load_raw<float>(at, big_endian);
    case ScalarType::f64: return load_raw<double>(at, big_endian);
  }
  return 0.0;
}

Role role_from_name(std::string_view name) noexcept {
  if (name == "x") return Role::x;
  if (name == "y") return Role::y;
  if (name == "z") return Role::z;
  if (name == "intensity" || name == "reflectance" || name == "i" || name == "scalar_intensity") {
    return Role::intensity;
  }
  if (name == "t" || name == "time" || name == "timestamp" || name == "offset_time") return Role::time;
  if (name == "ring") return Role::ring;
  return Role::none;
}

double time_scale_to_s(std::string_view name, ScalarType type) noexcept {
  constexpr double kNsToS = 1e-9;
  return name == "t" && is_unsigned(type) ? kNsToS : 1.0;
}

std::uint8_t fields_from_roles(const std::array<bool, kRoleCount>& present) noexcept {
  std::uint8_t fields = core::kFieldXyz;
  if (present[static_cast<std::size_t>(Role::intensity)]) fields |= core::kFieldIntensity;
  if (present[static_cast<std::size_t>(Role::time)]) fields |= core::kFieldTime;
  if (present[static_cast<std::size_t>(Role::ring)]) fields |= core::kFieldRing;
  return fields;
}

namespace {
constexpr double kFloatMax = std::numeric_limits<float>::max();

bool fits_float(double v) noexcept { return std::fabs(v) <= kFloatMax; }  // false for NaN too

/// double -> float without the undefined behaviour of converting a value beyond float's range.
float clamp_to_float(double v) noexcept {
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  return static_cast<float>(std::clamp(v, -kFloatMax, kFloatMax));
}
}  // namespace

void PointSink::add(const RoleValues& values) noexcept {
  const double x = values[static_cast<std::size_t>(Role::x)];
  const double y = values[static_cast<std::size_t>(Role::y)];
  const double z = values[static_cast<std::size_t>(Role::z)];
  if (!fits_float(x) || !fits_float(y) || !fits_float(z)) {
    ++result_.points_invalid;
    return;
  }
  if (result_.points_stored == out_.size()) {
    ++result_.points_dropped;
    return;
  }
  core::Point p;
  p.x_m = static_cast<float>(x);
  p.y_m = static_cast<float>(y);
  p.z_m = static_cast<float>(z);
  p.intensity = clamp_to_float(values[static_cast<std::size_t>(Role::intensity)]);
  p.t_rel_s = clamp_to_float(values[static_cast<std::size_t>(Role::time)]);
  const double ring = values[static_cast<std::size_t>(Role::ring)];
  constexpr double kMaxRing = 65535.0;
  // A NaN ring fails both comparisons and becomes 0, "unknown".
  p.ring = ring > 0.0 ? static_cast<std::uint16_t>(ring < kMaxRing ? ring : kMaxRing) : std::uint16_t{0};
  out_[result_.points_stored++] = p;
}

}  // namespace detail
}  // namespace edgepose::hal::replay
