// SPDX-License-Identifier: Apache-2.0
/// PoseMsg (FLU world and body) to the MAVLink external-vision messages (FRD frames), see docs/mavlink.md.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "edgepose/codec/mavlink_messages.hpp"
#include "edgepose/core/pose.hpp"

namespace edgepose::codec::mavlink {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// F = Rx(180 deg) = diag(1, -1, -1): maps FLU (x forward, y left, z up) axes to FRD
/// (x forward, y right, z down). F is its own inverse.
Eigen::Matrix3d flu_to_frd_axes() noexcept;

/// T_frdworld_frdbody = F * T_fluworld_flubody * F: both ends of the transform change axes.
Eigen::Isometry3d flu_to_frd(const Eigen::Isometry3d& T_world_body_flu) noexcept;

/// Covariance of [t r] re-expressed in FRD: J C J^T with J = blockdiag(F, F). The rotation
/// part is passed on as MAVLink's roll/pitch/yaw covariance (small-angle equivalence).
Matrix6d covariance_flu_to_frd(const Matrix6d& covariance_flu) noexcept;

/// The 21 floats of MAVLink's covariance fields: upper triangle, row-major (row 0: 6 entries,
/// row 1: 5, ...). With no covariance (NaN at (0,0)) the first entry is NaN and the rest 0.
std::array<float, 21> upper_triangle(const Matrix6d& covariance) noexcept;

/// time_usec from a capture time: ns / 1000, negative times as 0.
std::uint64_t time_usec(std::int64_t t_capture_ns) noexcept;

/// PoseMsg::quality (0..1) as ODOMETRY's quality percent (0..100, rounded, clamped).
std::int8_t quality_percent(float quality) noexcept;

/// ODOMETRY from a usable pose: frame_id MAV_FRAME_LOCAL_FRD, child_frame_id MAV_FRAME_BODY_FRD,
/// velocities NaN (not estimated), velocity_covariance NaN first.
Odometry to_odometry(const core::PoseMsg& pose, std::uint8_t reset_counter, std::uint8_t estimator_type) noexcept;

/// VISION_POSITION_ESTIMATE from a usable pose: FRD position, roll/pitch/yaw with
/// R = Rz(yaw) Ry(pitch) Rx(roll) (MAVLink's aerospace Euler order).
VisionPositionEstimate to_vision_position_estimate(const core::PoseMsg& pose, std::uint8_t reset_counter) noexcept;

}  // namespace edgepose::codec::mavlink
