// SPDX-License-Identifier: Apache-2.0
/// ImageFolderFrameSource: replays a folder of images (PNM; PNG/JPEG with OpenCV) as a FrameSource.
#pragma once

#include <memory>
#include <string>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/frame_source.hpp"
#include "edgepose/hal/replay/file_sequence.hpp"

namespace edgepose::hal::replay {

class ImageFolderFrameSource final : public FrameSource {
 public:
  struct Config {
    std::string path;                      ///< a folder of images, or one image
    std::size_t max_file_bytes = 32u << 20;
    std::size_t buffers = 4;
    double rate_hz = 0;
    bool loop = false;
  };
  explicit ImageFolderFrameSource(Config config) : config_(std::move(config)) {}

  std::string_view backend() const noexcept override { return "replay-images"; }
  SourceStats stats() const noexcept override { return stats_; }
  const core::Error& last_error() const noexcept { return last_error_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  core::Result<Frame> on_acquire(std::int64_t timeout_ns) noexcept override;
  core::Status on_release(const Frame& frame) noexcept override;

  Config config_;
  FileSequence files_;
  ReplayPacer pacer_;
  core::BufferPool pool_;
  std::unique_ptr<std::byte[]> file_bytes_;
  std::uint64_t sequence_ = 0;
  core::Error last_error_;
  SourceStats stats_;
};

}  // namespace edgepose::hal::replay
