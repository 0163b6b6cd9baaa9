// SPDX-License-Identifier: Apache-2.0
/// make_decoder: builds the PacketDecoder a lidar source's configuration names (Velodyne or Ouster).
#pragma once

#include <memory>
#include <string>

#include "edgepose/hal/lidar/packet_decoder.hpp"
#include "edgepose/hal/lidar/velodyne_decoder.hpp"

namespace edgepose::hal::lidar {

enum class LidarModel : std::uint8_t { velodyne_vlp16, velodyne_hdl32e, ouster };

/// Which decoder a source uses, as a board file would say it.
struct DecoderConfig {
  LidarModel model = LidarModel::velodyne_vlp16;
  DualReturn dual_return = DualReturn::strongest;  ///< Velodyne in dual-return mode
  std::string ouster_metadata;  ///< Ouster: path of the sensor metadata JSON (intrinsics, packet profile)
};

/// Allocates (configure-time). Errors: invalid_config (Ouster without a metadata path), and those
/// of load_ouster_metadata() and OusterDecoder::create().
core::Result<std::unique_ptr<PacketDecoder>> make_decoder(const DecoderConfig& config);

}  // namespace edgepose::hal::lidar
