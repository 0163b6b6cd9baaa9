// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/decoder_factory.hpp"

#include "edgepose/hal/lidar/ouster_decoder.hpp"

namespace edgepose::hal::lidar {

core::Result<std::unique_ptr<PacketDecoder>> make_decoder(const DecoderConfig& config) {
  switch (config.model) {
    case LidarModel::velodyne_vlp16:
    case LidarModel::velodyne_hdl32e: {
      const VelodyneModel model = config.model == LidarModel::velodyne_vlp16 ? VelodyneModel::vlp16 : VelodyneModel::hdl32e;
      return std::make_unique<VelodyneDecoder>(VelodyneDecoder::Config{model, config.dual_return});
    }
    case LidarModel::ouster: break;
  }
  if (config.ouster_metadata.empty()) {
    return core::fail(core::make_error(core::Errc::invalid_config, "lidar", "ouster_metadata: the sensor metadata JSON is required for Ouster"));
  }
  auto metadata = load_ouster_metadata(config.ouster_metadata);
  if (!metadata) return core::fail(metadata.error());
  auto decoder = OusterDecoder::create(*metadata);
  if (!decoder) return core::fail(decoder.error());
  return std::unique_ptr<PacketDecoder>(std::move(*decoder));
}

}  // namespace edgepose::hal::lidar
