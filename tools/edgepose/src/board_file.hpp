// SPDX-License-Identifier: Apache-2.0
/// Board files: the declarative description of one board (toolchain, backends, devices,
/// capacities, the pipeline and its outputs), loaded from YAML and validated field by field.
#pragma once

#include <cstdint>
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

/// Camera settings (`sources.<name>.camera`, backend aravis): what AravisFrameSource::Config
/// takes. Zero / negative values keep the camera's own setting.
struct CameraSpec {
  bool present = false;      ///< the board has a camera: mapping for this source
  std::string pixel_format = "mono8";  ///< mono8 | mono16 | rgb8 | bgr8 | bayer_rg8 | bayer_gb8
  double exposure_us = 0;
  double gain = -1;          ///< in the camera's unit (dB for SFNC Gain, counts for Basler GainRaw)
  std::uint32_t roi_x = 0, roi_y = 0, roi_width = 0, roi_height = 0;  ///< width/height 0: to the sensor edge
  std::string trigger = "free_run";    ///< free_run | software (the runner triggers each frame) | hardware
  std::string trigger_line = "Line1";  ///< hardware trigger input
  double frame_rate_hz = 0;            ///< free_run only
  std::uint32_t packet_size_bytes = 0;
  std::uint32_t socket_buffer_bytes = 0;
  std::size_t buffers = 0;             ///< pool slots (2..64); 0: capacities.buffers
  int control_timeout_ms = 200;        ///< liveness probe deadline
  int reconnect_backoff_min_ms = 100;
  int reconnect_backoff_max_ms = 2000;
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
  CameraSpec camera;  ///< aravis
};

/// `estimator.planar_target` (estimators/grasp/planar_target): the target and the camera.
struct PlanarTargetSpec {
  std::string template_path;  ///< 8-bit grey or colour image, resolved against the board file
  double width_m = 0;         ///< the template's full extent on the real target
  double height_m = 0;
  std::string intrinsics;     ///< K.yaml (OpenCV FileStorage), resolved against the board file
  std::string detector = "fast-hessian";  ///< fast-hessian | orb
  std::string colour = "grey";            ///< grey | invariant
  std::string deblur = "off";             ///< off | rl
  bool tracking = true;
  int min_inliers = 20;
};

/// `estimator.binpick_pnp` (estimators/bin_picking, docs/bin-picking-pnp.md): the block and the camera.
struct BinpickPnpSpec {
  std::string intrinsics;  ///< K.yaml (OpenCV FileStorage), resolved against the board file
  double block_mm[3] = {144.0, 20.0, 6.5};  ///< length, width, height of the block (mm)
  std::string hand_eye;    ///< HE.yaml (T = T_base_cam); "": poses are camera-from-block
  double tilt_prior_deg = -1.0;  ///< floor prior 1-sigma (deg); < 0: the estimator's default (none)
};

struct EstimatorSpec {
  std::string kind;    ///< scan: "scan-centroid", "lidar-odometry"; image: "planar-target", "binpick-pnp"
  std::string input;   ///< a source name
  std::size_t min_points = 10;  ///< scan-centroid: fewer points is no_target
  std::string config;  ///< lidar-odometry: settings YAML, resolved against the board file
  PlanarTargetSpec planar_target;  ///< planar-target
  BinpickPnpSpec binpick_pnp;      ///< binpick-pnp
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
