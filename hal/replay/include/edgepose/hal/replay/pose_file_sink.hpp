// SPDX-License-Identifier: Apache-2.0
/// PoseFileSink: records poses to a text file (KITTI 3x4 rows or CSV with status and covariance).
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "edgepose/hal/pose_sink.hpp"

namespace edgepose::hal::replay {

class PoseFileSink final : public PoseSink {
 public:
  enum class Format : std::uint8_t {
    kitti,  ///< 12 numbers per line: row-major [R | t], usable poses only (KITTI devkit layout)
    csv,    ///< every message: sequence, times, status, quality, position, quaternion wxyz, covariance diagonal
  };
  struct Config {
    std::string path;
    Format format = Format::csv;
    bool flush_each = false;  ///< fflush after each line (for tail -f); off keeps publish cheap
  };
  explicit PoseFileSink(Config config) : config_(std::move(config)) {}
  ~PoseFileSink() override;

  std::string_view backend() const noexcept override { return "pose-file"; }
  SinkStats stats() const noexcept override { return stats_; }

 private:
  core::Status on_configure() override;
  void on_stop() noexcept override;
  core::Status on_publish(const core::PoseMsg& pose) noexcept override;

  Config config_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> io_buffer_;  // given to setvbuf so stdio never allocates its own
  SinkStats stats_;
};

}  // namespace edgepose::hal::replay
