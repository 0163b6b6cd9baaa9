// SPDX-License-Identifier: Apache-2.0
// Pose CSV parsing with line-numbered errors; rotations through the core's conventions.
#include "edgepose/calibrate/pose_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace edgepose::calib {

namespace {

constexpr const char* kWhere = "pose_csv";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(out);
}

// Splits on commas into `fields`; returns the number of fields (more than fields.size() counts too).
std::size_t split(std::string_view line, std::array<std::string_view, 8>& fields) {
  std::size_t n = 0;
  for (;;) {
    const std::size_t comma = line.find(',');
    if (n < fields.size()) fields[n] = line.substr(0, comma);
    ++n;
    if (comma == std::string_view::npos) return n;
    line.remove_prefix(comma + 1);
  }
}

}  // namespace

core::Result<std::vector<Eigen::Isometry3d>> parse_pose_csv(std::string_view text, const char* name,
                                                           const PoseCsvFormat& format) {
  const std::size_t n_rot = core::value_count(format.rotation);
  const std::size_t n_cols = 3 + n_rot;
  const bool angles = format.rotation != core::RotationConvention::quaternion_wxyz;
  const double scale = angles && format.degrees ? std::numbers::pi / 180.0 : 1.0;
  std::vector<Eigen::Isometry3d> poses;
  bool header_allowed = true;
  int line_no = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    const std::string_view line = trim(text.substr(0, nl));
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    std::array<std::string_view, 8> f{};
    const std::size_t n = split(line, f);
    double first = 0;
    if (header_allowed && !parse_number(f[0], first)) {
      header_allowed = false;  // a header row: names, not numbers
      continue;
    }
    header_allowed = false;
    if (n != n_cols) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                         "%s:%d: expected %zu columns (x,y,z in mm, then %zu %s values), found %zu", name,
                                         line_no, n_cols, n_rot, core::to_string(format.rotation).data(), n));
    }
    std::array<double, 7> v{};
    for (std::size_t i = 0; i < n_cols; ++i) {
      if (!parse_number(f[i], v[i])) {
        const std::string field(trim(f[i]).substr(0, 24));
        return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s:%d: column %zu '%s' is not a finite number",
                                           name, line_no, i + 1, field.c_str()));
      }
    }
    core::RotationValues r{};
    for (std::size_t i = 0; i < n_rot; ++i) r[i] = v[3 + i] * scale;
    if (!angles && r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3] < 1e-12) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s:%d: quaternion is zero", name, line_no));
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = core::from_convention(r, format.rotation);
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    poses.push_back(T);
  }
  if (poses.empty()) {
    return core::fail(core::make_error(core::Errc::truncated, kWhere, "%s: no poses (one row per pose: x,y,z mm,rotation)", name));
  }
  return poses;
}

core::Result<std::vector<Eigen::Isometry3d>> read_pose_csv(const char* path, const PoseCsvFormat& format) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int e = errno;
    return core::fail(core::make_sys_error(e == ENOENT ? core::Errc::not_found : core::Errc::io_error, e, kWhere,
                                           "%s: cannot open pose file", path));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return core::fail(core::make_sys_error(core::Errc::io_error, errno, kWhere, "%s: read failed", path));
  return parse_pose_csv(text.str(), path, format);
}

}  // namespace edgepose::calib
