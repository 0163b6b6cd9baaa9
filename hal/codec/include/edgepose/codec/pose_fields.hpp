// SPDX-License-Identifier: Apache-2.0
/// The numbers a bus carries for one pose: position in the chosen length unit, rotation in the
/// chosen convention and angle unit. Shared by the Modbus and CAN codecs.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "edgepose/core/rotation.hpp"

namespace edgepose::codec {

enum class LengthUnit : std::uint8_t { m, mm };
enum class AngleUnit : std::uint8_t { rad, deg };

/// What a robot or PLC expects (ROBOT_CELL.md: never hard-coded, always a setting).
struct PoseEncoding {
  core::RotationConvention rotation = core::RotationConvention::quaternion_wxyz;
  LengthUnit length = LengthUnit::mm;
  AngleUnit angle = AngleUnit::deg;  ///< Euler angles and rotation vectors; quaternions are unitless
};

/// x, y, z, then value_count(rotation) rotation values; `count` of the 7 slots are used.
struct PoseFields {
  std::array<double, 7> values{};
  std::size_t count = 0;
};

PoseFields to_fields(const Eigen::Isometry3d& T, const PoseEncoding& encoding) noexcept;
/// Inverse of to_fields (decoders, tests, the bus monitor).
Eigen::Isometry3d from_fields(const PoseFields& fields, const PoseEncoding& encoding) noexcept;

std::string_view to_string(LengthUnit u) noexcept;
std::string_view to_string(AngleUnit u) noexcept;
std::optional<LengthUnit> parse_length_unit(std::string_view name) noexcept;  ///< "m" | "mm"
std::optional<AngleUnit> parse_angle_unit(std::string_view name) noexcept;    ///< "rad" | "deg"

}  // namespace edgepose::codec
