// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/pose_fields.hpp"

#include <numbers>

namespace edgepose::codec {

namespace {
double length_scale(LengthUnit u) noexcept { return u == LengthUnit::mm ? 1000.0 : 1.0; }
double angle_scale(const PoseEncoding& e) noexcept {
  if (e.rotation == core::RotationConvention::quaternion_wxyz) return 1.0;
  return e.angle == AngleUnit::deg ? 180.0 / std::numbers::pi : 1.0;
}
}  // namespace

PoseFields to_fields(const Eigen::Isometry3d& T, const PoseEncoding& encoding) noexcept {
  PoseFields f;
  const double ls = length_scale(encoding.length);
  for (int i = 0; i < 3; ++i) f.values[static_cast<std::size_t>(i)] = T.translation()(i) * ls;
  const core::RotationValues r = core::to_convention(T.linear(), encoding.rotation);
  const std::size_t n = core::value_count(encoding.rotation);
  const double as = angle_scale(encoding);
  for (std::size_t i = 0; i < n; ++i) f.values[3 + i] = r[i] * as;
  f.count = 3 + n;
  return f;
}

Eigen::Isometry3d from_fields(const PoseFields& fields, const PoseEncoding& encoding) noexcept {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double ls = length_scale(encoding.length);
  for (int i = 0; i < 3; ++i) T.translation()(i) = fields.values[static_cast<std::size_t>(i)] / ls;
  core::RotationValues r{};
  const double as = angle_scale(encoding);
  for (std::size_t i = 0; i < core::value_count(encoding.rotation); ++i) r[i] = fields.values[3 + i] / as;
  T.linear() = core::from_convention(r, encoding.rotation);
  return T;
}

std::string_view to_string(LengthUnit u) noexcept { return u == LengthUnit::mm ? "mm" : "m"; }
std::string_view to_string(AngleUnit u) noexcept { return u == AngleUnit::deg ? "deg" : "rad"; }

std::optional<LengthUnit> parse_length_unit(std::string_view name) noexcept {
  if (name == "m") return LengthUnit::m;
  if (name == "mm") return LengthUnit::mm;
  return std::nullopt;
}

std::optional<AngleUnit> parse_angle_unit(std::string_view name) noexcept {
  if (name == "rad") return AngleUnit::rad;
  if (name == "deg") return AngleUnit::deg;
  return std::nullopt;
}

}  // namespace edgepose::codec
