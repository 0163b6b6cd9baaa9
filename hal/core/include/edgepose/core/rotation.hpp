// SPDX-License-Identifier: Apache-2.0
/// Rotation conventions robots and PLCs expect, to and from a rotation matrix.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

namespace edgepose::core {

/// How a rotation is written as numbers. Angles in radians; the order of values is the order of
/// the name. All describe R such that p_parent = R * p_child.
enum class RotationConvention : std::uint8_t {
  quaternion_wxyz,  ///< (w, x, y, z), unit norm, w >= 0
  rotation_vector,  ///< (rx, ry, rz) = angle * axis (UR robots)
  fixed_xyz,        ///< (a, b, c): about fixed X by a, then fixed Y by b, then fixed Z by c:
                    ///< R = Rz(c) Ry(b) Rx(a) (FANUC W/P/R, Yaskawa Rx/Ry/Rz)
  intrinsic_zyx,    ///< (u, v, w): about Z by u, new Y' by v, new X'' by w: R = Rz(u) Ry(v) Rx(w)
                    ///< (Epson U/V/W, KUKA A/B/C)
  intrinsic_zyz,    ///< (a, b, c): about Z, new Y', new Z'': R = Rz(a) Ry(b) Rz(c) (Comau, Doosan)
};

/// Number of values a convention uses (3 or 4).
constexpr std::size_t value_count(RotationConvention c) noexcept {
  return c == RotationConvention::quaternion_wxyz ? 4 : 3;
}

std::string_view to_string(RotationConvention c) noexcept;
/// Parses the names printed by to_string ("quaternion_wxyz", "intrinsic_zyx", ...).
std::optional<RotationConvention> parse_rotation_convention(std::string_view name) noexcept;

/// Rotation values; only the first value_count(convention) entries are used, the rest are 0.
using RotationValues = std::array<double, 4>;

/// Writes R in a convention. Euler angles come out in (-pi, pi] (middle angle of zyx/xyz in
/// [-pi/2, pi/2], of zyz in [0, pi]); at gimbal lock the first angle absorbs the free rotation
/// and the last is 0. R must be a rotation matrix (orthonormal, det +1).
RotationValues to_convention(const Eigen::Matrix3d& R, RotationConvention c) noexcept;

/// Builds R from values in a convention (quaternions are normalised first).
Eigen::Matrix3d from_convention(const RotationValues& v, RotationConvention c) noexcept;

}  // namespace edgepose::core
