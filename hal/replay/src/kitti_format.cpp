// SPDX-License-Identifier: Apache-2.0
/// KITTI velodyne .bin parser: a bare array of little-endian float32 x, y, z, reflectance.
#include "cloud_formats.hpp"

namespace edgepose::hal::replay::detail {

namespace {
constexpr const char* kWhere = "kitti_format";
constexpr std::array<Role, 4> kColumns{Role::x, Role::y, Role::z, Role::intensity};
constexpr std::size_t kBytesPerPoint = kColumns.size() * sizeof(float);
}  // namespace

core::Result<CloudParseResult> parse_kitti_bin(std::span<const std::byte> bytes,
                                               std::span<core::Point> out, const char* path) noexcept {
  if (bytes.empty()) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: empty file, no points", path));
  }
  if (bytes.size() % kBytesPerPoint != 0) {
    return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                       "%s: size %zu bytes is not a multiple of %zu (float32 x y z reflectance)",
                                       path, bytes.size(), kBytesPerPoint));
  }
  CloudParseResult result;
  result.points_in_file = bytes.size() / kBytesPerPoint;
  result.fields = core::kFieldXyz | core::kFieldIntensity;
  PointSink sink(out, result);
  for (std::size_t i = 0; i < result.points_in_file; ++i) {
    const std::byte* at = bytes.data() + i * kBytesPerPoint;
    RoleValues values{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      values[static_cast<std::size_t>(kColumns[k])] = load_scalar(at + k * sizeof(float), ScalarType::f32, false);
    }
    sink.add(values);
  }
  return result;
}

}  // namespace edgepose::hal::replay::detail
