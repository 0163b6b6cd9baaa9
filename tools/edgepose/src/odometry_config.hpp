// SPDX-License-Identifier: Apache-2.0
/// Lidar-odometry settings from YAML (`edgepose odometry --config`, board files): every
/// LidarOdometry::Config field by name, validated with one-line errors.
#pragma once

#include <string>

#include "edgepose/core/result.hpp"
#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"

namespace edgepose::tools {

/// Overwrites the fields the file names; others keep their values. Errors: not_found,
/// corrupt_data (not YAML), invalid_config (unknown key, wrong type or range).
core::Status load_odometry_config(const std::string& path, est::LidarOdometry::Config& config);

}  // namespace edgepose::tools
