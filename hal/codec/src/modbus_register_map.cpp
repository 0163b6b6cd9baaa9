// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/modbus_register_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace edgepose::codec {

namespace {
constexpr std::array<std::string_view, 3> kFormatNames = {"float32", "int32", "int16"};
constexpr std::array<std::string_view, 8> kStatusNames = {"ok",      "no_object", "degenerate", "no_data",
                                                          "timeout", "fault",     "no_result",  "out_of_range"};
constexpr std::uint8_t kMaxDecimals = 7;

std::uint16_t words_per_value(NumberFormat f) noexcept { return f == NumberFormat::int16 ? 1 : 2; }

std::span<std::uint16_t, 2> pair(std::span<std::uint16_t> map, std::uint16_t offset) noexcept {
  return map.subspan(offset).first<2>();
}
std::span<const std::uint16_t, 2> pair(std::span<const std::uint16_t> map, std::uint16_t offset) noexcept {
  return map.subspan(offset).first<2>();
}

bool carries_pose(CellStatus s) noexcept { return s == CellStatus::ok || s == CellStatus::degenerate; }

// One pose value into its register(s); false when a scaled integer would not fit.
bool put_value(double v, std::uint8_t decimals, const RegisterMapConfig& c, std::span<std::uint16_t> regs) noexcept {
  if (c.format == NumberFormat::float32) {
    if (v == 0.0) v = 0.0;  // -0 (e.g. asin of a tiny negative) reads as 0x8000 on a PLC display
    put_f32(static_cast<float>(v), c.word_order, regs.first<2>());
    return std::isfinite(v);
  }
  const double scaled = std::round(v * std::pow(10.0, decimals));
  if (c.format == NumberFormat::int16) {
    if (!(scaled >= std::numeric_limits<std::int16_t>::min() && scaled <= std::numeric_limits<std::int16_t>::max())) return false;
    regs[0] = static_cast<std::uint16_t>(static_cast<std::int16_t>(scaled));
    return true;
  }
  if (!(scaled >= std::numeric_limits<std::int32_t>::min() && scaled <= std::numeric_limits<std::int32_t>::max())) return false;
  put_u32(static_cast<std::uint32_t>(static_cast<std::int32_t>(scaled)), c.word_order, regs.first<2>());
  return true;
}

double get_value(std::uint8_t decimals, const RegisterMapConfig& c, std::span<const std::uint16_t> regs) noexcept {
  if (c.format == NumberFormat::float32) return get_f32(regs.first<2>(), c.word_order);
  const double raw = c.format == NumberFormat::int16
                         ? static_cast<double>(static_cast<std::int16_t>(regs[0]))
                         : static_cast<double>(static_cast<std::int32_t>(get_u32(regs.first<2>(), c.word_order)));
  return raw / std::pow(10.0, decimals);
}

std::uint8_t decimals_of(std::size_t value_index, const RegisterMapConfig& c) noexcept {
  return value_index < 3 ? c.position_decimals : c.rotation_decimals;
}
}  // namespace

std::string_view to_string(NumberFormat f) noexcept { return kFormatNames[static_cast<std::size_t>(f)]; }

std::optional<NumberFormat> parse_number_format(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kFormatNames.size(); ++i) {
    if (kFormatNames[i] == name) return static_cast<NumberFormat>(i);
  }
  return std::nullopt;
}

std::string_view to_string(CellStatus s) noexcept {
  const auto i = static_cast<std::size_t>(s);
  return i < kStatusNames.size() ? kStatusNames[i] : "unknown";
}

std::uint16_t register_count(const RegisterMapConfig& config) noexcept {
  return static_cast<std::uint16_t>(reg::kPose + 7 * words_per_value(config.format));
}

std::uint16_t encoding_descriptor(const RegisterMapConfig& c) noexcept {
  unsigned d = static_cast<unsigned>(c.pose.rotation) & 0x7u;
  d |= (c.pose.length == LengthUnit::mm ? 1u : 0u) << 3;
  d |= (c.pose.angle == AngleUnit::deg ? 1u : 0u) << 4;
  d |= (static_cast<unsigned>(c.format) & 0x3u) << 5;
  d |= (static_cast<unsigned>(c.word_order) & 0x3u) << 8;
  d |= (c.position_decimals & 0x7u) << 10;
  d |= (c.rotation_decimals & 0x7u) << 13;
  return static_cast<std::uint16_t>(d);
}

std::optional<RegisterMapConfig> decode_encoding_descriptor(std::uint16_t d) noexcept {
  const unsigned rotation = d & 0x7u;
  const unsigned format = (d >> 5) & 0x3u;
  if (rotation > static_cast<unsigned>(core::RotationConvention::intrinsic_zyz) || format > 2 || (d & 0x80u) != 0) {
    return std::nullopt;
  }
  RegisterMapConfig c;
  c.pose.rotation = static_cast<core::RotationConvention>(rotation);
  c.pose.length = (d >> 3) & 1u ? LengthUnit::mm : LengthUnit::m;
  c.pose.angle = (d >> 4) & 1u ? AngleUnit::deg : AngleUnit::rad;
  c.format = static_cast<NumberFormat>(format);
  c.word_order = static_cast<WordOrder>((d >> 8) & 0x3u);
  c.position_decimals = static_cast<std::uint8_t>((d >> 10) & 0x7u);
  c.rotation_decimals = static_cast<std::uint8_t>((d >> 13) & 0x7u);
  return c;
}

bool encode_output(const CellOutput& out, const RegisterMapConfig& c, std::span<std::uint16_t> map) noexcept {
  map[reg::kCommandCount] = 0;  // the reserved register
  map[reg::kMagic] = reg::kMagicValue;
  map[reg::kMapVersion] = reg::kMapVersionValue;
  map[reg::kFirmwareVersion] = out.firmware_version;
  map[reg::kEncoding] = encoding_descriptor(c);
  map[reg::kHeartbeatOut] = out.heartbeat_out;
  map[reg::kState] = out.state;
  map[reg::kStatus] = static_cast<std::uint16_t>(out.status);
  map[reg::kDegenerateAxes] = out.degenerate_axes;
  // Every 32-bit value follows the one configured word order: a PLC sets it once per device.
  put_u32(out.sequence, c.word_order, pair(map, reg::kSequence));
  map[reg::kAcquisitionId] = out.acquisition_id;
  map[reg::kObjectCount] = out.object_count;
  map[reg::kObjectIndex] = out.object_index;
  const float q = std::isfinite(out.quality) ? std::clamp(out.quality, 0.0f, 1.0f) : 0.0f;
  map[reg::kQuality] = static_cast<std::uint16_t>(std::lround(q * 10000.0f));
  put_u32(out.capture_time_ms, c.word_order, pair(map, reg::kCaptureTimeMs));
  put_u32(out.latency_us, c.word_order, pair(map, reg::kLatencyUs));
  const std::array<std::uint32_t, 8> health = {out.health.frames,   out.health.source_timeouts, out.health.source_corrupt,
                                               out.health.watchdog_trips, out.health.triggers, out.health.trigger_timeouts,
                                               out.health.requests, out.health.rejected};
  for (std::size_t i = 0; i < health.size(); ++i) {
    put_u32(health[i], c.word_order, pair(map, static_cast<std::uint16_t>(reg::kHealth + 2 * i)));
  }

  const std::uint16_t words = words_per_value(c.format);
  const std::uint16_t end = register_count(c);
  std::fill(map.begin() + reg::kPose, map.begin() + end, std::uint16_t{0});
  if (!carries_pose(out.status)) return true;
  for (std::size_t i = 0; i < out.pose.count; ++i) {
    auto regs = map.subspan(reg::kPose + i * words, words);
    if (!put_value(out.pose.values[i], decimals_of(i, c), c, regs)) {
      std::fill(map.begin() + reg::kPose, map.begin() + end, std::uint16_t{0});
      return false;
    }
  }
  return true;
}

CellOutput decode_output(std::span<const std::uint16_t> map, const RegisterMapConfig& c) noexcept {
  CellOutput out;
  out.firmware_version = map[reg::kFirmwareVersion];
  out.heartbeat_out = map[reg::kHeartbeatOut];
  out.state = map[reg::kState];
  out.status = static_cast<CellStatus>(map[reg::kStatus]);
  out.degenerate_axes = static_cast<std::uint8_t>(map[reg::kDegenerateAxes]);
  out.sequence = get_u32(pair(map, reg::kSequence), c.word_order);
  out.acquisition_id = map[reg::kAcquisitionId];
  out.object_count = map[reg::kObjectCount];
  out.object_index = map[reg::kObjectIndex];
  out.quality = static_cast<float>(map[reg::kQuality]) / 10000.0f;
  out.capture_time_ms = get_u32(pair(map, reg::kCaptureTimeMs), c.word_order);
  out.latency_us = get_u32(pair(map, reg::kLatencyUs), c.word_order);
  std::array<std::uint32_t*, 8> health = {&out.health.frames,   &out.health.source_timeouts, &out.health.source_corrupt,
                                          &out.health.watchdog_trips, &out.health.triggers, &out.health.trigger_timeouts,
                                          &out.health.requests, &out.health.rejected};
  for (std::size_t i = 0; i < health.size(); ++i) {
    *health[i] = get_u32(pair(map, static_cast<std::uint16_t>(reg::kHealth + 2 * i)), c.word_order);
  }
  const std::uint16_t words = words_per_value(c.format);
  out.pose.count = 3 + core::value_count(c.pose.rotation);
  for (std::size_t i = 0; i < out.pose.count; ++i) {
    out.pose.values[i] = get_value(decimals_of(i, c), c, map.subspan(reg::kPose + i * words, words));
  }
  return out;
}

CellCommands decode_commands(std::span<const std::uint16_t> map) noexcept {
  return {map[reg::kHeartbeatIn], map[reg::kControl], map[reg::kTriggerId]};
}

}  // namespace edgepose::codec
