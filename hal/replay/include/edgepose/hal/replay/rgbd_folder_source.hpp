// SPDX-License-Identifier: Apache-2.0
/// RgbdFolderSource: replays colour + depth image pairs (Redwood / TUM layout) as an RgbdSource.
#pragma once

#include <memory>
#include <string>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/replay/file_sequence.hpp"
#include "edgepose/hal/rgbd_source.hpp"

namespace edgepose::hal::replay {

/// `path` holds `color/` and `depth/` folders whose sorted files pair up one to one; depth is
/// 16-bit grey (PNG or PGM) in units of depth_scale_m.
class RgbdFolderSource final : public RgbdSource {
 public:
  struct Config {
    std::string path;
    PinholeIntrinsics intrinsics;  ///< of the depth image (colour registered to it)
    float depth_scale_m = 0.001f;
    std::size_t max_file_bytes = 32u << 20;
    std::size_t buffers = 4;
    double rate_hz = 0;
    bool loop = false;
  };
  explicit RgbdFolderSource(Config config) : config_(std::move(config)) {}

  std::string_view backend() const noexcept override { return "replay-rgbd"; }
  SourceStats stats() const noexcept override { return stats_; }
  const core::Error& last_error() const noexcept { return last_error_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  core::Result<RgbdFrame> on_acquire(std::int64_t timeout_ns) noexcept override;
  core::Status on_release(const RgbdFrame& frame) noexcept override;

  Config config_;
  FileSequence color_files_;
  FileSequence depth_files_;
  ReplayPacer pacer_;
  core::BufferPool pool_;
  std::unique_ptr<std::byte[]> file_bytes_;
  std::size_t color_bytes_ = 0;
  std::uint64_t sequence_ = 0;
  core::Error last_error_;
  SourceStats stats_;
};

}  // namespace edgepose::hal::replay
