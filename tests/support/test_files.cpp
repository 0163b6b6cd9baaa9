// SPDX-License-Identifier: Apache-2.0
#include "test_files.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include "edgepose/hal/replay/file_bytes.hpp"
#include "edgepose/hal/replay/point_cloud_file.hpp"

namespace edgepose::test {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "test fixture: %s\n", what.c_str());
  std::abort();
}
}  // namespace

std::string shared_data(const std::string& relative) { return std::string(EDGEPOSE_SHARED_DATA_DIR) + "/" + relative; }

std::string scratch_dir(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  const fs::path dir = fs::path(tmp != nullptr ? tmp : "/tmp") / ("edgepose-test-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::vector<core::Point> load_cloud(const std::string& path) {
  constexpr std::size_t kMaxPoints = 1u << 20;
  std::vector<std::byte> bytes(64u << 20);
  std::vector<core::Point> points(kMaxPoints);
  std::vector<std::byte> scratch(kMaxPoints * 64);
  auto size = hal::replay::read_file_into(path.c_str(), bytes);
  if (!size) die(std::string(size.error().message()));
  auto format = hal::replay::cloud_format_from_path(path);
  if (!format) die(path + ": unknown format");
  auto parsed = hal::replay::parse_point_cloud(*format, {bytes.data(), *size}, points, scratch, path.c_str());
  if (!parsed) die(std::string(parsed.error().message()));
  points.resize(parsed->points_stored);
  return points;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) die(path + ": cannot write");
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_kitti_bin(const std::string& path, const std::vector<core::Point>& points) {
  std::string bytes;
  for (const core::Point& p : points) {
    const float v[4] = {p.x_m, p.y_m, p.z_m, p.intensity};
    bytes.append(reinterpret_cast<const char*>(v), sizeof v);
  }
  write_bytes(path, bytes);
}

void write_ascii_ply(const std::string& path, const std::vector<core::Point>& points) {
  std::ostringstream ss;
  ss << "ply\nformat ascii 1.0\nelement vertex " << points.size()
     << "\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\nend_header\n";
  ss.precision(9);
  for (const core::Point& p : points) ss << p.x_m << ' ' << p.y_m << ' ' << p.z_m << ' ' << p.intensity << '\n';
  write_bytes(path, ss.str());
}

void write_pnm(const std::string& path, std::uint32_t width, std::uint32_t height, int channels, unsigned seed) {
  std::string bytes = (channels == 1 ? "P5\n" : "P6\n") + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) bytes += static_cast<char>((x + y + seed) & 0xFFU);
    }
  }
  write_bytes(path, bytes);
}

}  // namespace edgepose::test
