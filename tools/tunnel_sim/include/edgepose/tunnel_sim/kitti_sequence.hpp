// SPDX-License-Identifier: Apache-2.0
/// Writes simulated sweeps and ground truth in the KITTI odometry layout.
#pragma once

#include <string>

#include "edgepose/core/result.hpp"
#include "edgepose/tunnel_sim/tunnel_simulator.hpp"

namespace edgepose::tunnel_sim {

/// Pass as `sweeps` to write the whole flight (TunnelSimulator::sweep_count()).
inline constexpr int kWholeFlight = -1;

/// Writes DIR/velodyne/NNNNNN.bin (float32 x y z intensity per point, as TunnelSimulator::sweep
/// gives them; KITTI has no per-point time), DIR/poses.txt (one row-major 3x4 line per sweep:
/// the lidar at sweep start in the first sweep's lidar frame, so line 0 is identity) and
/// DIR/times.txt (sweep start seconds), and DIR/prior.txt: a flight controller's motion
/// estimate in the same layout (prior_delta() chained, MotionPriorConfig's defaults), for
/// `edgepose odometry --prior`. DIR and DIR/velodyne are created if missing.
/// Errors: invalid_argument (sweeps 0 or below other than kWholeFlight, or kWholeFlight for a
/// hover), io_error (a folder or file could not be created or written; sys_errno set).
core::Status write_kitti_sequence(const SimConfig& config, const std::string& dir, int sweeps);

}  // namespace edgepose::tunnel_sim
