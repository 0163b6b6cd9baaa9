// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: OusterDecoder (LEGACY and RNG19) on arbitrary bytes, with small intrinsics so
// inputs of the exact packet size are easy to reach.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "edgepose/hal/lidar/ouster_decoder.hpp"

using namespace edgepose::hal::lidar;

namespace {
std::unique_ptr<OusterDecoder> make(OusterProfile profile) {
  OusterMetadata m;
  m.beam_altitude_deg = {10, 0, -10};
  m.beam_azimuth_deg = {2, 0, -2};
  m.pixels_per_column = 3;
  m.columns_per_packet = 2;
  m.columns_per_frame = 64;
  m.frames_per_second = 10;
  m.profile = profile;
  return std::move(*OusterDecoder::create(m));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::unique_ptr<OusterDecoder> decoders[] = {make(OusterProfile::legacy), make(OusterProfile::rng19_rfl8_sig16_nir16)};
  static std::vector<LidarReturn> out(6);
  if (size == 0) return 0;
  const OusterDecoder& d = *decoders[data[0] & 1U];
  std::vector<std::byte> packet(reinterpret_cast<const std::byte*>(data + 1), reinterpret_cast<const std::byte*>(data) + size);
  if ((data[0] & 2U) != 0) packet.resize(d.packet_bytes());  // pad or cut to the exact size
  auto info = d.decode(packet, out);
  if (info && info->returns > d.max_returns_per_packet()) __builtin_trap();
  return 0;
}
