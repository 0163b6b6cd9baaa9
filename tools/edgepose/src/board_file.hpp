// SPDX-License-Identifier: Apache-2.0
/// Board files: the declarative description of one board (toolchain, backends, devices,
/// capacities, the pipeline and its outputs), loaded from YAML and validated field by field.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "edgepose/core/result.hpp"
#include "edgepose/core/rotation.hpp"
#include "modbus_cell_sink.hpp"

namespace edgepose::tools {

enum class BackendMode : std::uint8_t { off, on, automatic };

/// Per-board sizes: everything the runtime allocates at configure time derives from these.
struct Capacities {
  std::size_t max_points = 131072;        ///< per sweep
  std::size_t max_file_bytes = 16u << 20;  ///< largest replay file
  std::size_t buffers = 4;                 ///< per source buffer pool
  std::size_t max_image_width = 4096;
  std::size_t max_image_height = 3072;
  std::size_t max_map_voxels = 200000;     ///< lidar odometry's local map
};

/// One data source: a backend name and its device or file settings.
struct SourceSpec {
  std::string name;     ///< key in `sources:`
  std::string backend;  ///< "replay-pcd", "mock-scan", "aravis", "velodyne-udp", ...
  std::string path;     ///< replay: file or folder, resolved against the board file's folder
  double rate_hz = 0;
  bool loop = false;
  std::string address;  ///< device IP / bind address
  int port = 0;
  std::string serial;
  std::string interface_name;
  std::string lidar;  ///< lidar sources: vlp16 | hdl32e | os1
  std::string meta;   ///< Ouster: sensor metadata JSON, resolved against the board file
};

struct EstimatorSpec {
  std::string kind;    ///< "scan-centroid" (placeholder) or "lidar-odometry"
  std::string input;   ///< a source name
  std::size_t min_points = 10;  ///< scan-centroid: fewer points is no_target
  std::string config;  ///< lidar-odometry: settings YAML, resolved against the board file
};

/// CAN outputs (docs/can.md): node id, the angle convention of the angles frame, heartbeat.
struct CanOutputSpec {
  int node_id = 1;  ///< 1..127
  core::RotationConvention angles = core::RotationConvention::intrinsic_zyx;
  int heartbeat_period_ms = 1000;  ///< 0: no heartbeat
};

/// MAVLink outputs (docs/mavlink.md).
struct MavlinkOutputSpec {
  int system_id = 1;       ///< usually the vehicle's (the autopilot's sysid)
  int component_id = 197;  ///< MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY
  bool odometry = true;    ///< ODOMETRY (331); false: VISION_POSITION_ESTIMATE (102)
  int heartbeat_period_ms = 1000;
};

struct OutputSpec {
  std::string kind;    ///< "pose-file", "modbus-tcp", "modbus-rtu", "modbus-client", "socketcan", ...
  std::string path;    ///< pose-file: resolved against the working directory
  std::string format;  ///< pose-file: csv | kitti
  std::string address; ///< modbus-tcp: bind address; modbus-client: the PLC's address
  int port = 0;
  int unit_id = 1;
  std::string interface_name;
  std::string device;  ///< serial outputs: /dev/ttyS1, a pty
  int baud = 19200;
  char parity = 'E';   ///< 'N' | 'E' | 'O'
  int max_clients = 4; ///< modbus-tcp
  ModbusCellConfig modbus;  ///< modbus-*: register map and handshake
  CanOutputSpec can;        ///< socketcan, can-udp
  MavlinkOutputSpec mavlink;  ///< mavlink-udp, mavlink-serial
};

struct RunnerSpec {
  int status_period_ms = 1000;
  int acquire_timeout_ms = 500;
  int watchdog_ms = 2000;      ///< a source or estimator stalled this long publishes lost/fault
  std::size_t max_frames = 0;  ///< 0: until the source ends or a signal
};

struct Board {
  std::string file;  ///< the path it was loaded from
  std::string name;
  std::string description;
  std::string arch;       ///< x86_64 | aarch64
  std::string toolchain;  ///< "" (native) or a file stem in toolchains/
  std::map<std::string, BackendMode> backends;
  Capacities capacities;
  std::vector<SourceSpec> sources;
  EstimatorSpec estimator;
  std::vector<OutputSpec> outputs;
  RunnerSpec runner;
};

/// Loads and validates a board file. Every error is one line naming the file, the field and
/// the expected form: "boards/x.yaml: sources.lidar.rate_hz: expected a number >= 0, got 'fast'".
/// Errors: not_found (no file), corrupt_data (not YAML), invalid_config (schema).
core::Result<Board> load_board(const std::string& path);

}  // namespace edgepose::tools
