// SPDX-License-Identifier: Apache-2.0
/// Runner: wires a board's source -> estimator -> sinks, runs the loop, reports status.
#pragma once

#include <atomic>
#include <cstdio>
#include <memory>
#include <vector>

#include "board_file.hpp"
#include "edgepose/hal/pose_sink.hpp"
#include "edgepose/hal/scan_source.hpp"
#include "scan_estimator.hpp"

namespace edgepose::tools {

struct RunSummary {
  std::uint64_t frames = 0;       ///< sweeps estimated
  std::uint64_t published = 0;    ///< poses handed to every sink
  std::uint64_t usable = 0;       ///< of those, status ok/degenerate
  std::uint64_t sink_failures = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t corrupt = 0;
  double elapsed_s = 0;
  const char* end_reason = "";  ///< "end of data", "signal", "max_frames", "source fault"
};

class Runner {
 public:
  /// Builds and configures every component the board names (this allocates; nothing after does).
  /// Errors: the first failing component's, with its name.
  static core::Result<std::unique_ptr<Runner>> build(const Board& board);

  /// Runs until the source ends, `stop` becomes true, or max_frames (0: board's value).
  /// Writes a status line every runner.status_period_ms to `status` (nullptr: silent).
  core::Result<RunSummary> run(const std::atomic<bool>& stop, std::size_t max_frames, std::FILE* status);

 private:
  explicit Runner(const Board& board);
  void publish(const core::PoseMsg& pose, RunSummary& summary) noexcept;
  core::PoseMsg status_only(core::PoseStatus status) noexcept;

  Board board_;
  std::unique_ptr<hal::ScanSource> source_;
  std::unique_ptr<ScanEstimator> estimator_;
  std::vector<std::unique_ptr<hal::PoseSink>> sinks_;
  std::uint64_t sequence_ = 0;
  core::PoseMsg last_frames_;  // frame names for status-only messages
};

}  // namespace edgepose::tools
