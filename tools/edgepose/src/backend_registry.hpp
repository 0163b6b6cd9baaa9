// SPDX-License-Identifier: Apache-2.0
/// The backend names a board file may use, what each is, and whether this binary has it.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "board_file.hpp"
#include "edgepose/hal/clock.hpp"
#include "edgepose/hal/frame_source.hpp"
#include "edgepose/hal/lidar/decoder_factory.hpp"
#include "edgepose/hal/pose_sink.hpp"
#include "edgepose/hal/rgbd_source.hpp"
#include "edgepose/hal/scan_source.hpp"

namespace edgepose::tools {

enum class BackendRole : std::uint8_t { scan, frame, rgbd, sink, any_source };

struct BackendInfo {
  std::string_view name;
  BackendRole role;
  bool built;                 ///< false: a known name whose backend is not in this build yet
  bool needs_path;            ///< replays or writes a file
  std::string_view provider;  ///< for "not built" messages: what brings it
};

/// nullptr for an unknown name.
const BackendInfo* find_backend(std::string_view name) noexcept;
/// Space-separated names with that role (any_source: every source role).
std::string backend_names(BackendRole role);
/// "scans", "images", "RGB-D frames", "poses" (for messages).
std::string_view role_name(BackendRole role) noexcept;

/// The estimator kinds a board may name, what they read, and whether this binary has them.
struct EstimatorInfo {
  std::string_view name;
  BackendRole input;          ///< scan or frame
  bool built;
  std::string_view provider;  ///< for "not built" messages
};
/// nullptr for an unknown kind.
const EstimatorInfo* find_estimator(std::string_view name) noexcept;
/// Space-separated kinds.
std::string estimator_names();
/// The one-line error for a known component this binary lacks: "backend 'x' is not built ...".
core::Error not_built_error(std::string_view what, std::string_view name, std::string_view provider);

/// Builds the source a board names, sized by the board's capacities (not yet configured).
/// Errors: unsupported (known backend not built in this binary), invalid_config (wrong role).
/// A lidar packet decoder for `lidar` (vlp16 | hdl32e | os1, the latter with its metadata JSON).
hal::lidar::DecoderConfig lidar_decoder(const std::string& lidar, const std::string& meta);
core::Result<std::unique_ptr<hal::ScanSource>> make_lidar_source(const SourceSpec& spec, const Capacities& caps);
core::Result<std::unique_ptr<hal::ScanSource>> make_scan_source(const SourceSpec& spec, const Capacities& caps);
/// Builds a camera or image-replay source (not yet configured). Errors as make_scan_source.
core::Result<std::unique_ptr<hal::FrameSource>> make_frame_source(const SourceSpec& spec, const Capacities& caps);
/// Builds the sink an output names (not yet configured); `clock` drives handshake timeouts.
core::Result<std::unique_ptr<hal::PoseSink>> make_pose_sink(const OutputSpec& spec, const hal::Clock& clock);

}  // namespace edgepose::tools
