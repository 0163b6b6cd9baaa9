// SPDX-License-Identifier: Apache-2.0
/// Parsers for point-cloud files: KITTI .bin, PCD (ascii, binary, binary_compressed), PLY
/// (ascii, binary little/big endian). Pure functions over bytes already in memory; no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "edgepose/core/result.hpp"
#include "edgepose/core/views.hpp"

namespace edgepose::hal::replay {

enum class CloudFormat : std::uint8_t { kitti_bin, pcd, ply };

std::string_view to_string(CloudFormat format) noexcept;
/// Parses "kitti", "pcd", "ply".
std::optional<CloudFormat> parse_cloud_format(std::string_view name) noexcept;
/// From the extension: .bin -> kitti_bin, .pcd, .ply (case-insensitive); nullopt otherwise.
std::optional<CloudFormat> cloud_format_from_path(std::string_view path) noexcept;

struct CloudParseResult {
  std::size_t points_in_file = 0;  ///< what the header (or file size) says
  std::size_t points_stored = 0;   ///< written to `out` (finite points only)
  std::size_t points_dropped = 0;  ///< beyond out.size(): cut, counted
  std::size_t points_invalid = 0;  ///< NaN/Inf coordinates skipped (organised PCDs have them)
  std::uint8_t fields = core::kFieldXyz;  ///< core::PointFields found in the file
};

/// Parses one file's bytes into `out`. `scratch` holds decompressed data for PCD
/// binary_compressed (needs points * bytes-per-point); may be empty for other formats.
/// `path` is only used to prefix error details ("scan.pcd: ...").
/// Field mapping: x y z -> x_m y_m z_m; intensity | reflectance | i | scalar_intensity -> intensity;
/// ring -> ring; t | time | timestamp | offset_time -> t_rel_s (seconds; "t" in ns
/// when its type is an unsigned integer, as Ouster's PCDs write it).
/// Errors: corrupt_data (bad magic, malformed header, missing x/y/z, unsupported field type
/// or ASCII value that is not a number), truncated (data ends before the header's count),
/// unsupported (e.g. PCD DATA type unknown, PLY version other than 1.0), overflow (scratch too
/// small), invalid_argument (`format` is not a CloudFormat value). Too small an `out` is not an
/// error: the excess is counted in points_dropped. PLY: only the vertex element is read; the
/// elements before it (list properties included) are walked past, those after it are ignored.
core::Result<CloudParseResult> parse_point_cloud(CloudFormat format, std::span<const std::byte> bytes,
                                                 std::span<core::Point> out, std::span<std::byte> scratch,
                                                 const char* path) noexcept;

}  // namespace edgepose::hal::replay
