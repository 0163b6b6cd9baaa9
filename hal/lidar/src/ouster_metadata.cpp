// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/ouster_metadata.hpp"

#include <cerrno>
#include <charconv>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

namespace edgepose::hal::lidar {

using core::Errc;
using core::fail;
using core::make_error;
using nlohmann::json;

namespace {

constexpr std::uint32_t kMaxPixels = 512;
constexpr std::uint32_t kMaxColumnsPerPacket = 256;
constexpr std::uint32_t kMaxColumnsPerFrame = 8192;

// Firmware 1.x/2.x keep fields at the top level or in data_format / config_params; 3.x nests them
// in beam_intrinsics, lidar_data_format and config_params. The first object holding `key` wins.
const json* find(const json& root, const char* key) {
  if (root.contains(key)) return &root[key];
  for (const char* group : {"data_format", "lidar_data_format", "beam_intrinsics", "config_params", "lidar_intrinsics"}) {
    if (root.contains(group) && root[group].is_object() && root[group].contains(key)) return &root[group][key];
  }
  return nullptr;
}

core::Result<std::vector<double>> number_array(const json& root, const char* key, const char* source) {
  const json* v = find(root, key);
  if (v == nullptr || !v->is_array() || v->empty()) {
    return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: %s: expected a non-empty array of numbers", source, key));
  }
  std::vector<double> out;
  out.reserve(v->size());
  for (const json& e : *v) {
    if (!e.is_number()) return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: %s: expected numbers", source, key));
    out.push_back(e.get<double>());
  }
  return out;
}

// An optional unsigned field: `fallback` when absent. Errors when present but not an integer in [1, max].
core::Result<std::uint32_t> count_field(const json& root, const char* key, std::uint32_t fallback, std::uint32_t max,
                                        const char* source) {
  const json* v = find(root, key);
  if (v == nullptr) return fallback;
  if (!v->is_number_unsigned() || v->get<std::uint64_t>() == 0 || v->get<std::uint64_t>() > max) {
    return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: %s: expected an integer in [1, %u]", source, key, max));
  }
  return static_cast<std::uint32_t>(v->get<std::uint64_t>());
}

// lidar_mode "<columns>x<frames per second>", e.g. "1024x10".
core::Status parse_lidar_mode(const json& root, OusterMetadata& m, std::uint32_t& mode_columns, const char* source) {
  const json* v = find(root, "lidar_mode");
  const std::string mode = v != nullptr && v->is_string() ? v->get<std::string>() : std::string();
  const auto x = mode.find('x');
  unsigned columns = 0;
  unsigned fps = 0;
  const char* end = mode.data() + mode.size();
  if (x == std::string::npos || std::from_chars(mode.data(), mode.data() + x, columns).ptr != mode.data() + x ||
      std::from_chars(mode.data() + x + 1, end, fps).ptr != end || columns == 0 || columns > kMaxColumnsPerFrame || fps == 0 ||
      fps > 100) {
    return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: lidar_mode: expected \"<columns>x<rate>\" such as \"1024x10\", got '%s'",
                           source, mode.c_str()));
  }
  mode_columns = columns;
  m.frames_per_second = fps;
  return {};
}

}  // namespace

core::Result<OusterMetadata> parse_ouster_metadata(std::string_view json_text, const char* source) {
  const json root = json::parse(json_text.begin(), json_text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.is_object()) {
    return fail(make_error(Errc::corrupt_data, "ouster_metadata", "%s: not a JSON object", source));
  }
  OusterMetadata m;
  auto altitude = number_array(root, "beam_altitude_angles", source);
  if (!altitude) return fail(altitude.error());
  auto azimuth = number_array(root, "beam_azimuth_angles", source);
  if (!azimuth) return fail(azimuth.error());
  if (altitude->size() != azimuth->size() || altitude->size() > kMaxPixels) {
    return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: beam_altitude_angles has %zu entries, beam_azimuth_angles %zu (max %u)",
                           source, altitude->size(), azimuth->size(), kMaxPixels));
  }
  m.beam_altitude_deg = std::move(*altitude);
  m.beam_azimuth_deg = std::move(*azimuth);

  if (const json* n = find(root, "lidar_origin_to_beam_origin_mm")) {
    if (!n->is_number()) return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: lidar_origin_to_beam_origin_mm: expected a number", source));
    m.lidar_origin_to_beam_origin_mm = n->get<double>();
  }
  if (const json* t = find(root, "lidar_to_sensor_transform")) {
    if (!t->is_array() || t->size() != 16) {
      return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: lidar_to_sensor_transform: expected 16 numbers", source));
    }
    for (std::size_t i = 0; i < 16; ++i) {
      if (!(*t)[i].is_number()) return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: lidar_to_sensor_transform: expected 16 numbers", source));
      m.lidar_to_sensor[i] = (*t)[i].get<double>();
    }
  }

  std::uint32_t mode_columns = 0;
  EDGEPOSE_TRY(parse_lidar_mode(root, m, mode_columns, source));
  auto columns_per_frame = count_field(root, "columns_per_frame", mode_columns, kMaxColumnsPerFrame, source);
  if (!columns_per_frame) return fail(columns_per_frame.error());
  auto columns_per_packet = count_field(root, "columns_per_packet", 16, kMaxColumnsPerPacket, source);
  if (!columns_per_packet) return fail(columns_per_packet.error());
  auto pixels = count_field(root, "pixels_per_column", static_cast<std::uint32_t>(m.beam_altitude_deg.size()), kMaxPixels, source);
  if (!pixels) return fail(pixels.error());
  if (*pixels > m.beam_altitude_deg.size()) {
    return fail(make_error(Errc::invalid_config, "ouster_metadata", "%s: pixels_per_column %u but only %zu beams", source, *pixels,
                           m.beam_altitude_deg.size()));
  }
  m.columns_per_frame = *columns_per_frame;
  m.columns_per_packet = *columns_per_packet;
  m.pixels_per_column = *pixels;

  if (const json* p = find(root, "udp_profile_lidar")) {
    const std::string profile = p->is_string() ? p->get<std::string>() : std::string("(not a string)");
    if (profile == "RNG19_RFL8_SIG16_NIR16") {
      m.profile = OusterProfile::rng19_rfl8_sig16_nir16;
    } else if (profile != "LEGACY") {
      return fail(make_error(Errc::unsupported, "ouster_metadata", "%s: udp_profile_lidar '%s': only LEGACY and RNG19_RFL8_SIG16_NIR16 are supported",
                             source, profile.c_str()));
    }
  }
  return m;
}

core::Result<OusterMetadata> load_ouster_metadata(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    return fail(core::make_sys_error(err == ENOENT ? Errc::not_found : Errc::io_error, err, "ouster_metadata", "%s", path.c_str()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return fail(make_error(Errc::io_error, "ouster_metadata", "%s: read failed", path.c_str()));
  return parse_ouster_metadata(text.str(), path.c_str());
}

}  // namespace edgepose::hal::lidar
