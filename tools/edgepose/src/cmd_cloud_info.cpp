// SPDX-License-Identifier: Apache-2.0
// edgepose cloud-info: reads one point-cloud file with the replay parsers and summarises it.
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_args.hpp"
#include "commands.hpp"
#include "edgepose/hal/replay/file_bytes.hpp"
#include "edgepose/hal/replay/point_cloud_file.hpp"
#include "json_line.hpp"

namespace edgepose::tools {

namespace {
constexpr std::size_t kMaxPoints = 4u << 20;
constexpr std::size_t kMaxFileBytes = 256u << 20;
constexpr std::size_t kScratchBytesPerPoint = 64;
}  // namespace

int cmd_cloud_info(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--json", "--help"}, {"--format"});
  if (args.flag("--help")) {
    std::puts("usage: edgepose cloud-info FILE [--format kitti|pcd|ply] [--json]\n\n"
              "Parses a KITTI .bin, PCD or PLY file and prints its point count, fields and bounding box.\n"
              "A truncated or malformed file gives one line naming the file and the problem, exit 2.");
    return kExitOk;
  }
  if (!args.error().empty() || args.positionals().size() != 1) {
    std::fprintf(stderr, "edgepose cloud-info: %s\n", args.error().empty() ? "expected one file" : args.error().c_str());
    return kExitUsage;
  }
  const std::string& path = args.positionals()[0];
  const auto format = args.option("--format") ? hal::replay::parse_cloud_format(*args.option("--format"))
                                              : hal::replay::cloud_format_from_path(path);
  if (!format) {
    std::fprintf(stderr, "edgepose cloud-info: %s: unknown format (use .bin, .pcd, .ply or --format)\n", path.c_str());
    return kExitUsage;
  }
  auto bytes = std::make_unique_for_overwrite<std::byte[]>(kMaxFileBytes);
  auto points = std::make_unique_for_overwrite<core::Point[]>(kMaxPoints);
  auto scratch = std::make_unique_for_overwrite<std::byte[]>(kMaxPoints * kScratchBytesPerPoint);
  auto size = hal::replay::read_file_into(path.c_str(), {bytes.get(), kMaxFileBytes});
  core::Result<hal::replay::CloudParseResult> parsed = size ? hal::replay::parse_point_cloud(
      *format, {bytes.get(), *size}, {points.get(), kMaxPoints}, {scratch.get(), kMaxPoints * kScratchBytesPerPoint},
      path.c_str()) : core::fail(size.error());
  if (!parsed) {
    std::fprintf(stderr, "edgepose cloud-info: %s\n", parsed.error().message().data());
    return kExitUsage;
  }
  float lo[3] = {INFINITY, INFINITY, INFINITY};
  float hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 0; i < parsed->points_stored; ++i) {
    const float v[3] = {points[i].x_m, points[i].y_m, points[i].z_m};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::fmin(lo[a], v[a]);
      hi[a] = std::fmax(hi[a], v[a]);
    }
  }
  auto has = [&](core::PointFields f) { return (parsed->fields & f) != 0; };
  char box[192];
  std::snprintf(box, sizeof box, "[[%.6g, %.6g, %.6g], [%.6g, %.6g, %.6g]]", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  if (args.flag("--json")) {
    JsonLine j;
    j.add("file", path).add("format", hal::replay::to_string(*format))
        .add("points", static_cast<std::uint64_t>(parsed->points_stored))
        .add("points_in_file", static_cast<std::uint64_t>(parsed->points_in_file))
        .add("points_invalid", static_cast<std::uint64_t>(parsed->points_invalid))
        .add("points_dropped", static_cast<std::uint64_t>(parsed->points_dropped))
        .add("intensity", has(core::kFieldIntensity)).add("time", has(core::kFieldTime)).add("ring", has(core::kFieldRing))
        .add_raw("bbox_m", parsed->points_stored > 0 ? box : "null");
    std::puts(j.str().c_str());
  } else {
    std::printf("%s: %s, %zu points (%zu in file, %zu invalid, %zu dropped), fields xyz%s%s%s, bbox %s m\n", path.c_str(),
                hal::replay::to_string(*format).data(), parsed->points_stored, parsed->points_in_file,
                parsed->points_invalid, parsed->points_dropped, has(core::kFieldIntensity) ? " intensity" : "",
                has(core::kFieldTime) ? " time" : "", has(core::kFieldRing) ? " ring" : "", box);
  }
  return kExitOk;
}

}  // namespace edgepose::tools
