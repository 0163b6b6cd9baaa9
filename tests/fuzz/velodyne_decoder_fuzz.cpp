// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: VelodyneDecoder on arbitrary bytes (VLP-16 and HDL-32E, both dual policies).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "edgepose/hal/lidar/velodyne_decoder.hpp"

using edgepose::hal::lidar::DualReturn;
using edgepose::hal::lidar::LidarReturn;
using edgepose::hal::lidar::VelodyneDecoder;
using edgepose::hal::lidar::VelodyneModel;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const VelodyneDecoder decoders[] = {VelodyneDecoder({VelodyneModel::vlp16, DualReturn::strongest}),
                                             VelodyneDecoder({VelodyneModel::hdl32e, DualReturn::last})};
  static std::vector<LidarReturn> out(VelodyneDecoder::kBlocks * VelodyneDecoder::kChannelsPerBlock);
  // Short inputs are padded to a packet so the fuzzer reaches the block parsing quickly.
  std::vector<std::byte> packet(reinterpret_cast<const std::byte*>(data), reinterpret_cast<const std::byte*>(data) + size);
  if (size > 0 && size < VelodyneDecoder::kPacketBytes && (data[0] & 1U) != 0) packet.resize(VelodyneDecoder::kPacketBytes);
  for (const VelodyneDecoder& d : decoders) {
    auto info = d.decode(packet, out);
    if (info && info->returns > out.size()) __builtin_trap();
  }
  return 0;
}
