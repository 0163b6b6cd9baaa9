// SPDX-License-Identifier: Apache-2.0
/// Runner: wires a board's source -> estimator -> sinks, runs the loop, reports status.
#pragma once

#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <vector>

#include "board_file.hpp"
#include "edgepose/hal/clock.hpp"
#include "edgepose/hal/pose_sink.hpp"
#include "pipeline_input.hpp"
#include "serviced_output.hpp"
#include "stall_watchdog.hpp"

namespace edgepose::tools {

struct RunSummary {
  std::uint64_t frames = 0;       ///< sweeps or images estimated
  std::uint64_t published = 0;    ///< poses handed to every sink
  std::uint64_t usable = 0;       ///< of those, status ok/degenerate
  std::uint64_t sink_failures = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t corrupt = 0;
  std::uint64_t watchdog_trips = 0;  ///< stalls reported by the watchdog
  std::uint64_t estimator_errors = 0;  ///< images the estimator could not read (published as fault)
  double elapsed_s = 0;
  const char* end_reason = "";  ///< "end of data", "signal", "max_frames", "source fault"
};

class Runner {
 public:
  /// Builds and configures every component the board names (this allocates; nothing after does).
  /// Scan sources feed scan estimators, camera and image sources image estimators.
  /// Errors: the first failing component's, with its name.
  static core::Result<std::unique_ptr<Runner>> build(const Board& board);
  /// Same with the source and estimator given (tests: a mock source, an allocation-free estimator).
  static core::Result<std::unique_ptr<Runner>> build(const Board& board, std::unique_ptr<PipelineInput> input);

  /// Runs until the source ends, `stop` becomes true, or max_frames (0: board's value). Each turn
  /// acquires a sample within runner.acquire_timeout_ms, estimates it, releases it and publishes
  /// the pose; a timeout or a vanished device publishes `lost` (the source reconnects itself).
  /// Writes a status line every runner.status_period_ms to `status` (nullptr: silent).
  /// A service thread meanwhile serves the Modbus cells and runs the watchdog: when the loop
  /// makes no progress for runner.watchdog_ms it publishes `lost` (stuck acquiring) or
  /// `fault` (stuck estimating) once per stall, so consumers never keep trusting the last pose.
  core::Result<RunSummary> run(const std::atomic<bool>& stop, std::size_t max_frames, std::FILE* status);

 private:
  explicit Runner(const Board& board);
  /// Hands one pose to every sink; returns how many failed. Thread-safe (sinks_mutex_).
  std::uint64_t publish(const core::PoseMsg& pose) noexcept;
  /// A pose-less message with the frames of the last estimate; never a repeated pose.
  std::uint64_t publish_status(core::PoseStatus status) noexcept;
  void serve(const std::atomic<bool>& done) noexcept;  // the service thread

  Board board_;
  hal::SteadyClock clock_;
  std::unique_ptr<PipelineInput> input_;  // the source and the estimator it feeds
  std::vector<std::unique_ptr<hal::PoseSink>> sinks_;
  std::vector<ServicedOutput*> serviced_;  // sinks with work of their own (owned by sinks_)
  std::mutex sinks_mutex_;              // guards publishing, sequence_ and last_frames_
  std::uint64_t sequence_ = 0;
  core::PoseMsg last_frames_;  // frame names for status-only messages
  StallWatchdog watchdog_;
};

}  // namespace edgepose::tools
