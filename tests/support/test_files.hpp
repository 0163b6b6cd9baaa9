// SPDX-License-Identifier: Apache-2.0
// Test fixtures on disk: scratch folders and writers for the formats the replay backends read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "edgepose/core/views.hpp"

namespace edgepose::test {

/// Path of a file in ../shared/data (the real sensor data beside the checkout).
std::string shared_data(const std::string& relative);

/// A fresh, empty folder under the test's temporary directory, unique per name.
std::string scratch_dir(const std::string& name);

/// Loads a real point cloud through the replay parser (aborts the test binary on failure).
std::vector<core::Point> load_cloud(const std::string& path);

void write_bytes(const std::string& path, const std::string& bytes);
std::string read_bytes(const std::string& path);
void write_kitti_bin(const std::string& path, const std::vector<core::Point>& points);
void write_ascii_ply(const std::string& path, const std::vector<core::Point>& points);
/// 8-bit P5 (channels 1) or P6 (channels 3), pattern (x + y + seed) mod 256.
void write_pnm(const std::string& path, std::uint32_t width, std::uint32_t height, int channels, unsigned seed);

}  // namespace edgepose::test
