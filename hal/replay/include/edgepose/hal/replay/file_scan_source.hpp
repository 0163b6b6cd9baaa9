// SPDX-License-Identifier: Apache-2.0
/// FileScanSource: replays KITTI .bin, PCD or PLY files (one file per sweep) as a ScanSource.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/replay/file_sequence.hpp"
#include "edgepose/hal/replay/point_cloud_file.hpp"
#include "edgepose/hal/scan_source.hpp"

namespace edgepose::hal::replay {

class FileScanSource final : public ScanSource {
 public:
  struct Config {
    std::string path;                   ///< a file or a folder of files; a KITTI `times.txt` in the
                                        ///< folder or its parent gives the sweeps' sample times
    std::optional<CloudFormat> format;  ///< nullopt: from each file's extension
    std::size_t max_points = 131072;    ///< per sweep; more are dropped and counted
    std::size_t max_file_bytes = 16u << 20;  ///< largest file accepted (bigger: corrupt, counted)
    std::size_t buffers = 4;
    double rate_hz = 0;  ///< 0: as fast as acquired
    bool loop = false;
  };
  explicit FileScanSource(Config config) : config_(std::move(config)) {}

  std::string_view backend() const noexcept override;
  SourceStats stats() const noexcept override { return stats_; }
  /// Files in the sequence (after configure).
  std::size_t file_count() const noexcept { return files_.size(); }
  /// The error of the last file that failed to load (for the runner's one-line report).
  const core::Error& last_error() const noexcept { return last_error_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  core::Status load_sweep_times();
  core::Result<Scan> on_acquire(std::int64_t timeout_ns) noexcept override;
  core::Status on_release(const Scan& scan) noexcept override;

  Config config_;
  FileSequence files_;
  ReplayPacer pacer_;
  core::BufferPool pool_;
  std::vector<std::int64_t> sweep_times_ns_;  // from a KITTI times.txt, when there is one
  std::unique_ptr<std::byte[]> file_bytes_;
  std::unique_ptr<std::byte[]> scratch_;
  std::size_t scratch_bytes_ = 0;
  std::uint64_t sequence_ = 0;
  core::Error last_error_;
  SourceStats stats_;
};

}  // namespace edgepose::hal::replay
