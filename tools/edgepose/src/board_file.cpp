// SPDX-License-Identifier: Apache-2.0
#include "board_file.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "backend_registry.hpp"
#include "yaml_fields.hpp"

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

const std::set<std::string> kBackendLibraries = {"opencv", "aravis", "libcamera", "libmodbus", "socketcan", "openni2"};

BackendMode parse_mode(const YAML::Node& n, const std::string& key) {
  const std::string v = n.IsScalar() ? n.Scalar() : "";
  if (v == "on" || v == "true") return BackendMode::on;
  if (v == "off" || v == "false") return BackendMode::off;
  if (v == "auto") return BackendMode::automatic;
  Fields::fail_at(key, "expected on, off or auto, got " + shown(n));
}

std::string resolve(const std::string& board_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(board_file).parent_path() / path).lexically_normal().string();
}

// sources.<name>.camera: AravisFrameSource's settings (hal/aravis, docs/aravis.md).
CameraSpec parse_camera(const YAML::Node& node, const std::string& where) {
  Fields f(node, where);
  CameraSpec c;
  c.present = true;
  c.pixel_format = f.one_of("pixel_format", {"mono8", "mono16", "rgb8", "bgr8", "bayer_rg8", "bayer_gb8"}, false, c.pixel_format);
  c.exposure_us = f.number("exposure_us", 0, 1e7, 0);
  c.gain = f.number("gain", 0, 1e6, -1);
  if (const YAML::Node n = f.get("roi", false)) {
    Fields r(n, f.key("roi"));
    c.roi_x = static_cast<std::uint32_t>(r.count("x", 0, 16383, 0));
    c.roi_y = static_cast<std::uint32_t>(r.count("y", 0, 16383, 0));
    c.roi_width = static_cast<std::uint32_t>(r.count("width", 0, 16384, 0));
    c.roi_height = static_cast<std::uint32_t>(r.count("height", 0, 16384, 0));
    r.reject_unknown();
  }
  c.trigger = f.one_of("trigger", {"free_run", "software", "hardware"}, false, c.trigger);
  c.trigger_line = f.string("trigger_line", false, c.trigger_line);
  c.frame_rate_hz = f.number("frame_rate_hz", 0, 100000, 0);
  c.packet_size_bytes = static_cast<std::uint32_t>(f.count("packet_size_bytes", 0, 65535, 0));
  c.socket_buffer_bytes = static_cast<std::uint32_t>(f.count("socket_buffer_bytes", 0, std::size_t{1} << 30, 0));
  c.buffers = f.count("buffers", 2, 64, 0);
  c.control_timeout_ms = static_cast<int>(f.count("control_timeout_ms", 1, 60000, 200));
  c.reconnect_backoff_min_ms = static_cast<int>(f.count("reconnect_backoff_min_ms", 1, 600000, 100));
  c.reconnect_backoff_max_ms = static_cast<int>(f.count("reconnect_backoff_max_ms", 1, 600000, 2000));
  f.reject_unknown();
  if (c.frame_rate_hz > 0 && c.trigger != "free_run") {
    Fields::fail_at(f.key("frame_rate_hz"), "applies to trigger free_run only, got trigger " + c.trigger);
  }
  if (c.reconnect_backoff_max_ms < c.reconnect_backoff_min_ms) {
    Fields::fail_at(f.key("reconnect_backoff_max_ms"), "must be >= reconnect_backoff_min_ms (" +
                                                          std::to_string(c.reconnect_backoff_min_ms) + ")");
  }
  return c;
}

// estimator.planar_target: the target's template, metric size and the camera's intrinsics.
PlanarTargetSpec parse_planar_target(const YAML::Node& node, const std::string& where, const std::string& board_file) {
  Fields f(node, where);
  PlanarTargetSpec p;
  p.template_path = resolve(board_file, f.string("template", true));
  const YAML::Node size = f.get("target_size_m", true);
  double wh[2] = {0, 0};
  if (!size.IsSequence() || size.size() != 2 || !YAML::convert<double>::decode(size[0], wh[0]) ||
      !YAML::convert<double>::decode(size[1], wh[1]) || !(wh[0] > 0 && wh[0] < 1000) || !(wh[1] > 0 && wh[1] < 1000)) {
    Fields::fail_at(f.key("target_size_m"), "expected [width, height] in metres, each in (0, 1000), got " + shown(size));
  }
  p.width_m = wh[0];
  p.height_m = wh[1];
  p.intrinsics = resolve(board_file, f.string("intrinsics", true));
  p.detector = f.one_of("detector", {"fast-hessian", "orb"}, false, p.detector);
  p.colour = f.one_of("colour", {"grey", "invariant"}, false, p.colour);
  // YAML 1.1 reads a bare `off` as a boolean; yaml-cpp keeps the scalar text, so both spellings work.
  p.deblur = f.one_of("deblur", {"off", "rl"}, false, p.deblur);
  p.tracking = f.boolean("tracking", true);
  p.min_inliers = static_cast<int>(f.count("min_inliers", 4, 100000, 20));
  f.reject_unknown();
  return p;
}

// estimator.binpick_pnp: the camera's intrinsics, the block's size, the hand-eye (optional).
BinpickPnpSpec parse_binpick_pnp(const YAML::Node& node, const std::string& where, const std::string& board_file) {
  Fields f(node, where);
  BinpickPnpSpec p;
  p.intrinsics = resolve(board_file, f.string("intrinsics", true));
  if (const YAML::Node size = f.get("block_size_mm", false)) {
    double v[3] = {0, 0, 0};
    bool ok = size.IsSequence() && size.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) ok = YAML::convert<double>::decode(size[i], v[i]) && v[i] > 0 && v[i] < 10000;
    if (!ok || !(v[0] >= v[1])) {
      Fields::fail_at(f.key("block_size_mm"), "expected [length, width, height] in mm, each in (0, 10000), length >= width, got " +
                                                  shown(size));
    }
    for (std::size_t i = 0; i < 3; ++i) p.block_mm[i] = v[i];
  }
  p.hand_eye = resolve(board_file, f.string("hand_eye", false));
  p.tilt_prior_deg = f.number("tilt_prior_deg", 0, 45, -1.0);
  f.reject_unknown();
  return p;
}

SourceSpec parse_source(const std::string& name, const YAML::Node& node, const std::string& board_file) {
  Fields f(node, "sources." + name);
  SourceSpec s;
  s.name = name;
  s.backend = f.string("backend", true);
  if (find_backend(s.backend) == nullptr || find_backend(s.backend)->role == BackendRole::sink) {
    Fields::fail_at(f.key("backend"), "unknown source backend '" + s.backend + "' (known: " +
                                          backend_names(BackendRole::any_source) + ")");
  }
  s.path = resolve(board_file, f.string("path", false));
  s.rate_hz = f.number("rate_hz", 0, 10000, 0);
  s.loop = f.boolean("loop", false);
  s.address = f.string("address", false);
  s.port = static_cast<int>(f.count("port", 0, 65535, 0));
  s.serial = f.string("serial", false);
  s.interface_name = f.string("interface", false);
  s.lidar = f.one_of("lidar", {"vlp16", "hdl32e", "os1"}, false, s.backend == "ouster-udp" ? "os1" : "vlp16");
  s.meta = resolve(board_file, f.string("meta", false));
  if (const YAML::Node n = f.get("camera", false)) {
    const BackendInfo* info = find_backend(s.backend);
    if (info->role != BackendRole::frame || info->needs_path) {
      Fields::fail_at(f.key("camera"), "camera settings apply to camera backends (aravis, libcamera), not " + s.backend);
    }
    s.camera = parse_camera(n, f.key("camera"));
  }
  f.reject_unknown();
  if (s.lidar == "os1" && s.meta.empty()) Fields::fail_at(f.key("meta"), "missing (an os1 needs its metadata JSON)");
  if (s.backend == "aravis" && s.address.empty() && s.serial.empty()) {
    Fields::fail_at(f.key("address"), "missing (aravis needs the camera's address or serial)");
  }
  if (find_backend(s.backend)->needs_path && s.path.empty()) {
    Fields::fail_at(f.key("path"), "missing (backend " + s.backend + " replays files)");
  }
  return s;
}

codec::RegisterMapConfig parse_register_map(const YAML::Node& node, const std::string& where) {
  Fields f(node, where);
  codec::RegisterMapConfig m;
  m.base_address = static_cast<std::uint16_t>(f.count("base_address", 0, 65535 - 64, 0));
  m.pose.rotation = *core::parse_rotation_convention(
      f.one_of("rotation", {"quaternion_wxyz", "rotation_vector", "fixed_xyz", "intrinsic_zyx", "intrinsic_zyz"}, false,
               "quaternion_wxyz"));
  m.pose.length = *codec::parse_length_unit(f.one_of("length_unit", {"m", "mm"}, false, "mm"));
  m.pose.angle = *codec::parse_angle_unit(f.one_of("angle_unit", {"rad", "deg"}, false, "deg"));
  m.format = *codec::parse_number_format(f.one_of("number_format", {"float32", "int32", "int16"}, false, "float32"));
  m.word_order = *codec::parse_word_order(f.one_of("word_order", {"abcd", "cdab", "badc", "dcba"}, false, "abcd"));
  m.position_decimals = static_cast<std::uint8_t>(f.count("position_decimals", 0, 7, 0));
  m.rotation_decimals = static_cast<std::uint8_t>(f.count("rotation_decimals", 0, 7, 0));
  f.reject_unknown();
  if (m.format == codec::NumberFormat::float32 && (m.position_decimals != 0 || m.rotation_decimals != 0)) {
    Fields::fail_at(f.key("number_format"), "decimals apply to int32/int16 only; float32 carries them itself");
  }
  return m;
}

void parse_handshake(const YAML::Node& node, const std::string& where, ModbusCellConfig& c) {
  Fields f(node, where);
  c.triggered = f.one_of("mode", {"continuous", "triggered"}, false, "continuous") == "triggered";
  c.trigger_timeout_ms = static_cast<int>(f.count("trigger_timeout_ms", 1, 600000, 2000));
  c.max_pose_age_ms = static_cast<int>(f.count("max_pose_age_ms", 1, 600000, 500));
  c.peer_heartbeat_timeout_ms = static_cast<int>(f.count("peer_heartbeat_timeout_ms", 0, 600000, 0));
  f.reject_unknown();
}

CanOutputSpec parse_can(const YAML::Node& node, const std::string& where) {
  Fields f(node, where);
  CanOutputSpec c;
  c.node_id = static_cast<int>(f.count("node_id", 1, 127, 1));
  c.angles = *core::parse_rotation_convention(
      f.one_of("angles", {"rotation_vector", "fixed_xyz", "intrinsic_zyx", "intrinsic_zyz"}, false, "intrinsic_zyx"));
  c.heartbeat_period_ms = static_cast<int>(f.count("heartbeat_period_ms", 0, 60000, 1000));
  f.reject_unknown();
  return c;
}

MavlinkOutputSpec parse_mavlink(const YAML::Node& node, const std::string& where) {
  Fields f(node, where);
  MavlinkOutputSpec m;
  m.system_id = static_cast<int>(f.count("system_id", 1, 255, 1));
  m.component_id = static_cast<int>(f.count("component_id", 1, 255, 197));
  m.odometry = f.one_of("message", {"odometry", "vision_position_estimate"}, false, "odometry") == "odometry";
  m.heartbeat_period_ms = static_cast<int>(f.count("heartbeat_period_ms", 0, 60000, 1000));
  f.reject_unknown();
  return m;
}

OutputSpec parse_output(std::size_t index, const YAML::Node& node) {
  Fields f(node, "outputs[" + std::to_string(index) + "]");
  OutputSpec o;
  o.kind = f.string("kind", true);
  const BackendInfo* info = find_backend(o.kind);
  if (info == nullptr || info->role != BackendRole::sink) {
    Fields::fail_at(f.key("kind"), "unknown output '" + o.kind + "' (known: " + backend_names(BackendRole::sink) + ")");
  }
  o.path = f.string("path", false);
  o.format = f.one_of("format", {"csv", "kitti"}, false, "csv");
  o.address = f.string("address", false);
  // Modbus's registered port unless set; 0 asks the system for a free one (tests).
  o.port = static_cast<int>(f.count("port", 0, 65535, o.kind.starts_with("modbus-") ? 502 : o.kind == "mavlink-udp" ? 14550 : 0));
  o.unit_id = static_cast<int>(f.count("unit_id", 0, 247, 1));
  o.interface_name = f.string("interface", false);
  o.device = f.string("device", false);
  o.baud = static_cast<int>(f.count("baud", 300, 4000000, o.kind == "mavlink-serial" ? 921600 : 19200));
  const std::string parity = f.one_of("parity", {"none", "even", "odd"}, false, "even");
  o.parity = parity == "none" ? 'N' : parity == "even" ? 'E' : 'O';
  o.max_clients = static_cast<int>(f.count("max_clients", 1, 32, 4));
  if (const YAML::Node n = f.get("register_map", false)) o.modbus.map = parse_register_map(n, f.key("register_map"));
  if (const YAML::Node n = f.get("handshake", false)) parse_handshake(n, f.key("handshake"), o.modbus);
  if (const YAML::Node n = f.get("can", false)) o.can = parse_can(n, f.key("can"));
  if (const YAML::Node n = f.get("mavlink", false)) o.mavlink = parse_mavlink(n, f.key("mavlink"));
  f.reject_unknown();
  if (o.kind == "socketcan" && o.interface_name.empty()) Fields::fail_at(f.key("interface"), "missing (socketcan needs an interface, e.g. can0)");
  if (o.kind == "can-udp" && o.port == 0) Fields::fail_at(f.key("port"), "missing (can-udp sends to address:port)");
  if (o.kind == "mavlink-serial" && o.device.empty()) Fields::fail_at(f.key("device"), "missing (mavlink-serial needs a serial device)");
  if (o.kind == "modbus-rtu" && o.device.empty()) Fields::fail_at(f.key("device"), "missing (modbus-rtu needs a serial device)");
  if (o.kind == "modbus-client" && o.address.empty()) Fields::fail_at(f.key("address"), "missing (the PLC's address)");
  if (info->needs_path && o.path.empty()) Fields::fail_at(f.key("path"), "missing (output " + o.kind + " writes a file)");
  return o;
}

Board parse_board(const YAML::Node& root, const std::string& file) {
  Fields top(root, "");
  Board b;
  b.file = file;
  b.name = top.string("board", true);
  b.description = top.string("description", false);
  b.arch = top.one_of("arch", {"x86_64", "aarch64"}, true);
  b.toolchain = top.string("toolchain", false);
  if (b.arch == "aarch64" && b.toolchain.empty()) Fields::fail_at("toolchain", "missing (required for arch aarch64)");

  if (const YAML::Node n = top.get("backends", false)) {
    Fields f(n, "backends");
    for (const auto& kv : n) {
      const std::string lib = kv.first.Scalar();
      if (!kBackendLibraries.contains(lib)) {
        Fields::fail_at("backends." + lib, "unknown library (known: opencv aravis libcamera libmodbus socketcan openni2)");
      }
      b.backends[lib] = parse_mode(kv.second, "backends." + lib);
      f.get(lib, false);
    }
  }

  if (const YAML::Node n = top.get("capacities", false)) {
    Fields f(n, "capacities");
    Capacities& c = b.capacities;
    c.max_points = f.count("max_points", 1, 1u << 24, c.max_points);
    c.max_file_bytes = f.count("max_file_bytes", 1024, std::size_t{1} << 31, c.max_file_bytes);
    c.buffers = f.count("buffers", 1, 64, c.buffers);
    c.max_image_width = f.count("max_image_width", 1, 16384, c.max_image_width);
    c.max_image_height = f.count("max_image_height", 1, 16384, c.max_image_height);
    c.max_map_voxels = f.count("max_map_voxels", 1, 1u << 24, c.max_map_voxels);
    f.reject_unknown();
  }

  const YAML::Node sources = top.get("sources", true);
  if (!sources.IsMap() || sources.size() == 0) Fields::fail_at("sources", "expected a mapping of named sources, got " + shown(sources));
  for (const auto& kv : sources) b.sources.push_back(parse_source(kv.first.Scalar(), kv.second, file));

  {
    Fields f(top.get("estimator", true), "estimator");
    b.estimator.kind = f.string("kind", true);
    const EstimatorInfo* kind = find_estimator(b.estimator.kind);
    if (kind == nullptr) {
      Fields::fail_at("estimator.kind", "unknown estimator '" + b.estimator.kind + "' (known: " + estimator_names() + ")");
    }
    b.estimator.input = f.string("input", true);
    b.estimator.min_points = f.count("min_points", 1, 1u << 24, b.estimator.min_points);
    b.estimator.config = resolve(file, f.string("config", false));
    const YAML::Node planar = f.get("planar_target", false);
    if (b.estimator.kind == "planar-target") {
      if (!planar) Fields::fail_at("estimator.planar_target", "missing (planar-target needs template, target_size_m, intrinsics)");
      b.estimator.planar_target = parse_planar_target(planar, "estimator.planar_target", file);
    } else if (planar) {
      Fields::fail_at("estimator.planar_target", "applies to kind planar-target only, got kind " + b.estimator.kind);
    }
    const YAML::Node binpick = f.get("binpick_pnp", false);
    if (b.estimator.kind == "binpick-pnp") {
      if (!binpick) Fields::fail_at("estimator.binpick_pnp", "missing (binpick-pnp needs intrinsics)");
      b.estimator.binpick_pnp = parse_binpick_pnp(binpick, "estimator.binpick_pnp", file);
    } else if (binpick) {
      Fields::fail_at("estimator.binpick_pnp", "applies to kind binpick-pnp only, got kind " + b.estimator.kind);
    }
    f.reject_unknown();
    const SourceSpec* input = nullptr;
    for (const auto& s : b.sources) input = s.name == b.estimator.input ? &s : input;
    if (input == nullptr) Fields::fail_at("estimator.input", "no source named '" + b.estimator.input + "'");
    const BackendRole gives = find_backend(input->backend)->role;
    if (gives != kind->input) {
      Fields::fail_at("estimator.input", b.estimator.kind + " reads " + std::string(role_name(kind->input)) + ", got source '" +
                                             input->name + "' (" + input->backend + ") which gives " + std::string(role_name(gives)));
    }
    if ((b.estimator.kind == "planar-target" || b.estimator.kind == "binpick-pnp") && input->camera.present && input->camera.pixel_format != "mono8" &&
        input->camera.pixel_format != "rgb8" && input->camera.pixel_format != "bgr8") {
      Fields::fail_at("sources." + input->name + ".camera.pixel_format",
                      b.estimator.kind + " reads mono8, rgb8 or bgr8, got " + input->camera.pixel_format);
    }
  }

  const YAML::Node outputs = top.get("outputs", true);
  if (!outputs.IsSequence() || outputs.size() == 0) Fields::fail_at("outputs", "expected a non-empty list, got " + shown(outputs));
  for (std::size_t i = 0; i < outputs.size(); ++i) b.outputs.push_back(parse_output(i, outputs[i]));

  if (const YAML::Node n = top.get("runner", false)) {
    Fields f(n, "runner");
    b.runner.status_period_ms = static_cast<int>(f.count("status_period_ms", 10, 60000, 1000));
    b.runner.acquire_timeout_ms = static_cast<int>(f.count("acquire_timeout_ms", 1, 60000, 500));
    b.runner.max_frames = f.count("max_frames", 0, std::size_t{1} << 40, 0);
    b.runner.watchdog_ms = static_cast<int>(f.count("watchdog_ms", 10, 600000, 2000));
    f.reject_unknown();
    if (b.runner.watchdog_ms <= b.runner.acquire_timeout_ms) {
      Fields::fail_at("runner.watchdog_ms", "must exceed runner.acquire_timeout_ms (" +
                                                std::to_string(b.runner.acquire_timeout_ms) + "): a timed-out acquire is not a stall");
    }
  }
  top.reject_unknown();
  return b;
}

}  // namespace

core::Result<Board> load_board(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return fail(make_error(Errc::not_found, "board", "%s: no such board file", path.c_str()));
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return fail(make_error(Errc::corrupt_data, "board", "%s: line %d: not valid YAML: %s", path.c_str(), e.mark.line + 1,
                           e.msg.c_str()));
  }
  try {
    return parse_board(root, path);
  } catch (const SchemaError& e) {
    return fail(make_error(Errc::invalid_config, "board", "%s: %s", path.c_str(), e.what()));
  } catch (const YAML::Exception& e) {
    return fail(make_error(Errc::invalid_config, "board", "%s: line %d: %s", path.c_str(), e.mark.line + 1, e.msg.c_str()));
  }
}

}  // namespace edgepose::tools
