// SPDX-License-Identifier: Apache-2.0
/// Motion compensation of a sweep under constant velocity, and per-point time from azimuth
/// for formats that carry none (KITTI .bin).
#pragma once

#include <Eigen/Geometry>
#include <span>

#include "edgepose/core/views.hpp"

namespace edgepose::est {

/// Moves every point into the sensor frame at sweep start: p0 = exp(t_i * xi) p_i, where xi is
/// the body twist per second (constant-velocity model, as KISS-ICP Sec. III-A).
/// `times_s` holds each point's time since sweep start. exp() is evaluated at 65 knots over
/// the sweep's time span and interpolated linearly between them: the interpolation error is
/// under |xi|^2 (span / 64)^2 / 8 |p|, below 0.01 mm for a drone's motion within one sweep.
void deskew(std::span<Eigen::Vector3d> points, std::span<const float> times_s, const Eigen::Matrix<double, 6, 1>& twist_per_s) noexcept;

/// Direction a spinning lidar turns, seen from above (+z). Velodyne and Ouster turn clockwise.
enum class SpinDirection : std::uint8_t { clockwise, counter_clockwise };

/// Fills times_s from each point's azimuth relative to `start_azimuth_rad` (that of the
/// sweep's first point: atan2(y, x)), for a sweep of `period_s` (0.1 s at 10 Hz).
void times_from_azimuth(std::span<const Eigen::Vector3d> points, double start_azimuth_rad, double period_s,
                        SpinDirection spin, std::span<float> times_s) noexcept;

}  // namespace edgepose::est
