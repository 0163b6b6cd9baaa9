// SPDX-License-Identifier: Apache-2.0
/// FileSequence: the sorted files a replay source plays, and its position; paced by rate.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::replay {

class FileSequence {
 public:
  /// `path` is one file or a folder; a folder contributes its regular files whose extension
  /// (lower case, with the dot) is in `extensions`, sorted by name. Allocates.
  /// Errors: not_found (no such path), invalid_config (folder without matching files,
  /// or a single file with another extension). Details name the path.
  core::Status open(const std::string& path, std::span<const std::string_view> extensions);

  /// The next file's path, or nullptr at the end (when not looping). Never allocates.
  const char* next() noexcept;
  void rewind() noexcept { position_ = 0; }
  /// Index of the file next() returned last (valid after a non-null next()).
  std::size_t last_index() const noexcept { return position_ - 1; }
  void set_loop(bool loop) noexcept { loop_ = loop; }

  std::size_t size() const noexcept { return files_.size(); }
  const std::string& file(std::size_t i) const noexcept { return files_[i]; }

 private:
  std::vector<std::string> files_;
  std::size_t position_ = 0;
  bool loop_ = false;
};

/// Paces a replay to a rate: wait() returns when the next sample is due, or reports that the
/// caller's timeout would pass first. rate 0 means "as fast as acquired".
class ReplayPacer {
 public:
  void set_rate_hz(double rate_hz) noexcept { period_ns_ = rate_hz > 0 ? static_cast<std::int64_t>(1e9 / rate_hz) : 0; }
  void restart() noexcept { next_due_ns_ = 0; }
  /// Sleeps until the next sample is due if that is within timeout_ns. Errors: timeout
  /// (slept timeout_ns, sample not yet due).
  core::Status wait(std::int64_t timeout_ns) noexcept;

 private:
  std::int64_t period_ns_ = 0;
  std::int64_t next_due_ns_ = 0;
};

}  // namespace edgepose::hal::replay
