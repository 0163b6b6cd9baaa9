# SPDX-License-Identifier: Apache-2.0
# Lidar backends: Velodyne and Ouster packet decoders, sweep assembly, pcap replay and live UDP.
find_package(nlohmann_json 3 REQUIRED)  # Ouster metadata JSON, read at configure(); Debian nlohmann-json3-dev

edgepose_library(hal_lidar
  SOURCES src/velodyne_decoder.cpp src/ouster_metadata.cpp src/ouster_decoder.cpp src/decoder_factory.cpp
          src/sweep_assembler.cpp src/pcap_reader.cpp src/packet_scan_source.cpp src/pcap_scan_source.cpp
          src/udp_scan_source.cpp
  PUBLIC_DEPS edgepose::hal
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
