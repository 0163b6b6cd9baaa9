// SPDX-License-Identifier: Apache-2.0
#include "backend_registry.hpp"

#include <algorithm>
#include <array>
#include <utility>
#include <filesystem>

#include "edgepose/hal/lidar/pcap_scan_source.hpp"
#include "can_output.hpp"
#include "edgepose/hal/mavlink/mavlink_pose_sink.hpp"
#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#include "edgepose/hal/socketcan/udp_can_bus.hpp"
#if EDGEPOSE_HAVE_SOCKETCAN
#include "edgepose/hal/socketcan/socket_can_bus.hpp"
#endif
#if EDGEPOSE_HAVE_LIBMODBUS
#include "edgepose/hal/modbus/modbus_rtu_server.hpp"
#include "edgepose/hal/modbus/modbus_tcp_client.hpp"
#endif
#include "edgepose/hal/lidar/udp_scan_source.hpp"
#include "edgepose/hal/replay/file_scan_source.hpp"
#include "edgepose/hal/replay/image_folder_frame_source.hpp"
#if EDGEPOSE_HAVE_ARAVIS
#include "edgepose/hal/aravis/aravis_frame_source.hpp"
#endif
#include "edgepose/hal/replay/pose_file_sink.hpp"

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
constexpr std::uint16_t kFirmwareVersion = EDGEPOSE_FIRMWARE_VERSION;  // major << 8 | minor
#if EDGEPOSE_HAVE_SOCKETCAN
constexpr bool kHaveSocketCan = true;
#else
constexpr bool kHaveSocketCan = false;
#endif
#if EDGEPOSE_HAVE_LIBMODBUS
constexpr bool kHaveLibmodbus = true;
#else
constexpr bool kHaveLibmodbus = false;
#endif
#if EDGEPOSE_HAVE_ARAVIS
constexpr bool kHaveAravis = true;
#else
constexpr bool kHaveAravis = false;
#endif
#if EDGEPOSE_HAVE_PLANAR_TARGET
constexpr bool kHavePlanarTarget = true;
#else
constexpr bool kHavePlanarTarget = false;
#endif
#if EDGEPOSE_RUNNER_BINPICK_PNP
constexpr bool kHaveBinpickPnp = true;
#else
constexpr bool kHaveBinpickPnp = false;
#endif

// The single list of backend names. Known-but-not-built entries let a board for real hardware
// validate on any machine, and make `edgepose run` say what is missing instead of "unknown".
constexpr std::array<BackendInfo, 19> kBackends = {{
    {"replay-kitti", BackendRole::scan, true, true, ""},
    {"replay-pcd", BackendRole::scan, true, true, ""},
    {"replay-ply", BackendRole::scan, true, true, ""},
    {"replay-images", BackendRole::frame, true, true, ""},
    {"replay-rgbd", BackendRole::rgbd, true, true, ""},
    {"velodyne-udp", BackendRole::scan, true, false, ""},
    {"ouster-udp", BackendRole::scan, true, false, ""},
    {"replay-pcap", BackendRole::scan, true, true, ""},
    {"aravis", BackendRole::frame, kHaveAravis, false, "Aravis 0.8 (libaravis-dev, EDGEPOSE_WITH_ARAVIS)"},
    {"libcamera", BackendRole::frame, false, false, "the camera HAL (issue 5)"},
    {"openni2", BackendRole::rgbd, false, false, "an RGB-D HAL (not scheduled)"},
    {"pose-file", BackendRole::sink, true, true, ""},
    {"modbus-tcp", BackendRole::sink, true, false, ""},
    {"modbus-rtu", BackendRole::sink, kHaveLibmodbus, false, "libmodbus (libmodbus-dev, EDGEPOSE_WITH_LIBMODBUS)"},
    {"modbus-client", BackendRole::sink, kHaveLibmodbus, false, "libmodbus (libmodbus-dev, EDGEPOSE_WITH_LIBMODBUS)"},
    {"socketcan", BackendRole::sink, kHaveSocketCan, false, "Linux SocketCAN headers (EDGEPOSE_WITH_SOCKETCAN)"},
    {"can-udp", BackendRole::sink, true, false, ""},
    {"mavlink-udp", BackendRole::sink, true, false, ""},
    {"mavlink-serial", BackendRole::sink, true, false, ""},
}};

constexpr std::array<EstimatorInfo, 4> kEstimators = {{
    {"scan-centroid", BackendRole::scan, true, ""},
    {"lidar-odometry", BackendRole::scan, true, ""},
    {"planar-target", BackendRole::frame, kHavePlanarTarget,
     "OpenCV features2d/calib3d/imgcodecs (estimators/grasp/planar_target, EDGEPOSE_WITH_OPENCV)"},
    {"binpick-pnp", BackendRole::frame, kHaveBinpickPnp,
     "OpenCV calib3d/imgproc (estimators/bin_picking, edgepose_est_bin_picking_pnp, EDGEPOSE_WITH_OPENCV)"},
}};

bool role_matches(BackendRole have, BackendRole want) {
  return have == want || (want == BackendRole::any_source && have != BackendRole::sink);
}

core::Error not_built(const BackendInfo& info) { return not_built_error("backend", info.name, info.provider); }
}  // namespace

core::Error not_built_error(std::string_view what, std::string_view name, std::string_view provider) {
  return make_error(Errc::unsupported, "runner", "%.*s '%.*s' is not built into this binary yet: it comes with %.*s",
                    static_cast<int>(what.size()), what.data(), static_cast<int>(name.size()), name.data(),
                    static_cast<int>(provider.size()), provider.data());
}

std::string_view role_name(BackendRole role) noexcept {
  switch (role) {
    case BackendRole::scan: return "scans";
    case BackendRole::frame: return "images";
    case BackendRole::rgbd: return "RGB-D frames";
    case BackendRole::sink: return "poses";
    case BackendRole::any_source: break;
  }
  return "samples";
}

const EstimatorInfo* find_estimator(std::string_view name) noexcept {
  for (const EstimatorInfo& e : kEstimators) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::string estimator_names() {
  std::string out;
  for (const EstimatorInfo& e : kEstimators) out.append(out.empty() ? "" : " ").append(e.name);
  return out;
}

const BackendInfo* find_backend(std::string_view name) noexcept {
  for (const BackendInfo& b : kBackends) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

std::string backend_names(BackendRole role) {
  std::string out;
  for (const BackendInfo& b : kBackends) {
    if (role_matches(b.role, role)) out.append(out.empty() ? "" : " ").append(b.name);
  }
  return out;
}

hal::lidar::DecoderConfig lidar_decoder(const std::string& lidar, const std::string& meta) {
  hal::lidar::DecoderConfig d;
  d.model = lidar == "os1"      ? hal::lidar::LidarModel::ouster
            : lidar == "hdl32e" ? hal::lidar::LidarModel::velodyne_hdl32e
                                : hal::lidar::LidarModel::velodyne_vlp16;
  d.ouster_metadata = meta;
  return d;
}

core::Result<std::unique_ptr<hal::ScanSource>> make_lidar_source(const SourceSpec& spec, const Capacities& caps) {
  hal::lidar::PacketSourceOptions options;
  options.decoder = lidar_decoder(spec.backend == "ouster-udp" ? "os1" : spec.lidar, spec.meta);
  options.max_points = caps.max_points;
  options.buffers = caps.buffers;
  if (spec.backend == "replay-pcap") {
    hal::lidar::PcapScanSource::Config config;
    static_cast<hal::lidar::PacketSourceOptions&>(config) = options;
    config.path = spec.path;
    config.passes = spec.loop ? 0 : 1;
    if (spec.port != 0) config.port = static_cast<std::uint16_t>(spec.port);
    return std::make_unique<hal::lidar::PcapScanSource>(std::move(config));
  }
  hal::lidar::UdpScanSource::Config config;
  static_cast<hal::lidar::PacketSourceOptions&>(config) = options;
  if (!spec.address.empty()) config.bind_address = spec.address;
  if (spec.port != 0) config.port = static_cast<std::uint16_t>(spec.port);
  return std::make_unique<hal::lidar::UdpScanSource>(std::move(config));
}

core::Result<std::unique_ptr<hal::ScanSource>> make_scan_source(const SourceSpec& spec, const Capacities& caps) {
  const BackendInfo* info = find_backend(spec.backend);
  if (info != nullptr && !info->built) return fail(not_built(*info));  // first: no build of it would do
  if (info == nullptr || info->role != BackendRole::scan) {
    return fail(make_error(Errc::invalid_config, "runner", "source '%s': backend '%s' does not produce scans",
                           spec.name.c_str(), spec.backend.c_str()));
  }
  if (spec.backend == "replay-pcap" || spec.backend == "velodyne-udp" || spec.backend == "ouster-udp") {
    return make_lidar_source(spec, caps);
  }
  hal::replay::FileScanSource::Config config;
  config.path = spec.path;
  config.format = hal::replay::parse_cloud_format(spec.backend.substr(std::string_view("replay-").size()));
  config.max_points = caps.max_points;
  config.max_file_bytes = caps.max_file_bytes;
  config.buffers = caps.buffers;
  config.rate_hz = spec.rate_hz;
  config.loop = spec.loop;
  return std::make_unique<hal::replay::FileScanSource>(std::move(config));
}

namespace {
#if EDGEPOSE_HAVE_ARAVIS
core::Result<std::unique_ptr<hal::FrameSource>> make_aravis_source(const SourceSpec& spec, const Capacities& caps) {
  namespace arv = hal::aravis;
  const CameraSpec& cam = spec.camera;
  arv::AravisFrameSource::Config c;
  c.address = spec.address;
  c.serial = spec.serial;
  static constexpr std::array<std::pair<std::string_view, core::PixelFormat>, 6> kFormats = {{
      {"mono8", core::PixelFormat::mono8}, {"mono16", core::PixelFormat::mono16}, {"rgb8", core::PixelFormat::rgb8},
      {"bgr8", core::PixelFormat::bgr8}, {"bayer_rg8", core::PixelFormat::bayer_rg8}, {"bayer_gb8", core::PixelFormat::bayer_gb8},
  }};
  for (const auto& [name, format] : kFormats) {
    if (name == cam.pixel_format) c.pixel_format = format;
  }
  c.exposure_us = cam.exposure_us;
  c.gain = cam.gain;
  c.roi = {cam.roi_x, cam.roi_y, cam.roi_width, cam.roi_height};
  c.frame_rate_hz = cam.frame_rate_hz;
  c.trigger = cam.trigger == "software"   ? arv::TriggerMode::software
              : cam.trigger == "hardware" ? arv::TriggerMode::hardware
                                          : arv::TriggerMode::free_run;
  c.trigger_line = cam.trigger_line;
  c.packet_size_bytes = cam.packet_size_bytes;
  c.socket_buffer_bytes = cam.socket_buffer_bytes;
  c.buffers = cam.buffers != 0 ? cam.buffers : std::max<std::size_t>(caps.buffers, 2);
  c.control_timeout_ms = cam.control_timeout_ms;
  c.reconnect_backoff_min_ms = cam.reconnect_backoff_min_ms;
  c.reconnect_backoff_max_ms = cam.reconnect_backoff_max_ms;
  return std::make_unique<arv::AravisFrameSource>(std::move(c));
}
#endif
}  // namespace

core::Result<std::unique_ptr<hal::FrameSource>> make_frame_source(const SourceSpec& spec, const Capacities& caps) {
  const BackendInfo* info = find_backend(spec.backend);
  if (info != nullptr && !info->built) return fail(not_built(*info));
  if (info == nullptr || info->role != BackendRole::frame) {
    return fail(make_error(Errc::invalid_config, "runner", "source '%s': backend '%s' does not produce images",
                           spec.name.c_str(), spec.backend.c_str()));
  }
#if EDGEPOSE_HAVE_ARAVIS
  if (spec.backend == "aravis") {
    if (spec.address.empty() && spec.serial.empty()) {
      return fail(make_error(Errc::invalid_config, "runner", "source '%s': aravis needs an address or a serial",
                             spec.name.c_str()));
    }
    return make_aravis_source(spec, caps);
  }
#endif
  hal::replay::ImageFolderFrameSource::Config config;
  config.path = spec.path;
  config.max_file_bytes = caps.max_file_bytes;
  config.buffers = caps.buffers;
  config.rate_hz = spec.rate_hz;
  config.loop = spec.loop;
  return std::make_unique<hal::replay::ImageFolderFrameSource>(std::move(config));
}

namespace {
// The transport under a Modbus cell: a bank holding the map at its base address, where peers
// may write the command block only.
std::unique_ptr<hal::ModbusLink> make_modbus_link(const OutputSpec& spec) {
  const codec::RegisterMapConfig& map = spec.modbus.map;
  const auto bank = static_cast<std::uint16_t>(map.base_address + codec::register_count(map));
  const auto unit = static_cast<std::uint8_t>(spec.unit_id);
#if EDGEPOSE_HAVE_LIBMODBUS
  if (spec.kind == "modbus-rtu") {
    hal::modbus::ModbusRtuServer::Config c;
    c.device = spec.device;
    c.baud = spec.baud;
    c.parity = spec.parity;
    c.unit_id = unit;
    c.register_count = bank;
    c.writable_first = map.base_address;
    c.writable_count = codec::reg::kCommandCount;
    return std::make_unique<hal::modbus::ModbusRtuServer>(std::move(c));
  }
  if (spec.kind == "modbus-client") {
    // Client mode: the map lives in the PLC's registers from base_address on.
    hal::modbus::ModbusTcpClient::Config c;
    c.host = spec.address;
    c.port = static_cast<std::uint16_t>(spec.port);
    c.unit_id = unit;
    c.register_count = bank;
    return std::make_unique<hal::modbus::ModbusTcpClient>(std::move(c));
  }
#endif
  hal::modbus::ModbusTcpServer::Config c;
  if (!spec.address.empty()) c.bind_address = spec.address;
  c.port = static_cast<std::uint16_t>(spec.port);
  c.unit_id = unit;
  c.register_count = bank;
  c.writable_first = map.base_address;
  c.writable_count = codec::reg::kCommandCount;
  c.max_clients = static_cast<std::size_t>(spec.max_clients);
  return std::make_unique<hal::modbus::ModbusTcpServer>(std::move(c));
}

std::unique_ptr<hal::PoseSink> make_can_output(const OutputSpec& spec, const hal::Clock& clock) {
  hal::socketcan::CanPoseSink::Config config;
  config.layout.node_id = static_cast<std::uint8_t>(spec.can.node_id);
  config.layout.angles = spec.can.angles;
  config.heartbeat_period_ns = std::int64_t{spec.can.heartbeat_period_ms} * core::kNsPerMs;
  std::unique_ptr<hal::CanBus> bus;
#if EDGEPOSE_HAVE_SOCKETCAN
  if (spec.kind == "socketcan") {
    hal::socketcan::SocketCanBus::Config c;
    c.interface = spec.interface_name;
    bus = std::make_unique<hal::socketcan::SocketCanBus>(std::move(c));
  }
#endif
  if (!bus) {
    hal::socketcan::UdpCanBus::Config c;
    if (!spec.address.empty()) c.peer_address = spec.address;
    c.peer_port = static_cast<std::uint16_t>(spec.port);
    bus = std::make_unique<hal::socketcan::UdpCanBus>(std::move(c));
  }
  return std::make_unique<CanOutput>(std::move(bus), config, clock);
}

std::unique_ptr<hal::PoseSink> make_mavlink_output(const OutputSpec& spec, const hal::Clock& clock) {
  hal::mavlink::MavlinkOptions options;
  options.system_id = static_cast<std::uint8_t>(spec.mavlink.system_id);
  options.component_id = static_cast<std::uint8_t>(spec.mavlink.component_id);
  options.message = spec.mavlink.odometry ? hal::mavlink::PoseMessage::odometry
                                          : hal::mavlink::PoseMessage::vision_position_estimate;
  options.heartbeat_period_ns = std::int64_t{spec.mavlink.heartbeat_period_ms} * core::kNsPerMs;
  if (spec.kind == "mavlink-serial") {
    hal::mavlink::MavlinkSerialPoseSink::Config c;
    c.mavlink = options;
    c.serial.device = spec.device;
    c.serial.baud = static_cast<std::uint32_t>(spec.baud);
    return std::make_unique<hal::mavlink::MavlinkSerialPoseSink>(c, &clock);
  }
  hal::mavlink::MavlinkUdpPoseSink::Config c;
  c.mavlink = options;
  if (!spec.address.empty()) c.udp.peer_address = spec.address;
  c.udp.peer_port = static_cast<std::uint16_t>(spec.port);
  return std::make_unique<hal::mavlink::MavlinkUdpPoseSink>(c, &clock);
}
}  // namespace

core::Result<std::unique_ptr<hal::PoseSink>> make_pose_sink(const OutputSpec& spec, const hal::Clock& clock) {
  const BackendInfo* info = find_backend(spec.kind);
  if (info == nullptr || info->role != BackendRole::sink) {
    return fail(make_error(Errc::invalid_config, "runner", "output '%s' is not a pose sink", spec.kind.c_str()));
  }
  if (!info->built) return fail(not_built(*info));
  if (spec.kind.starts_with("modbus-")) {
    ModbusCellConfig config = spec.modbus;
    config.firmware_version = kFirmwareVersion;
    return std::make_unique<ModbusCellSink>(make_modbus_link(spec), config, clock);
  }
  if (spec.kind == "socketcan" || spec.kind == "can-udp") return make_can_output(spec, clock);
  if (spec.kind.starts_with("mavlink-")) return make_mavlink_output(spec, clock);
  // An output folder is created here, at configure time, so a fresh checkout runs as is.
  const std::filesystem::path parent = std::filesystem::path(spec.path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  hal::replay::PoseFileSink::Config config;
  config.path = spec.path;
  config.format = spec.format == "kitti" ? hal::replay::PoseFileSink::Format::kitti : hal::replay::PoseFileSink::Format::csv;
  return std::make_unique<hal::replay::PoseFileSink>(std::move(config));
}

}  // namespace edgepose::tools
