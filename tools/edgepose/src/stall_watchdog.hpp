// SPDX-License-Identifier: Apache-2.0
/// StallWatchdog: notices a processing loop that has stopped making progress and says, once
/// per stall, what to tell consumers: `lost` when stuck waiting for input, `fault` when stuck
/// inside the estimator. The loop calls progress(); another thread calls check().
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>

#include "edgepose/core/pose.hpp"

namespace edgepose::tools {

class StallWatchdog {
 public:
  enum class Phase : std::uint8_t { acquiring, estimating };

  explicit StallWatchdog(std::int64_t limit_ns) noexcept : limit_ns_(limit_ns) {}

  /// The loop is alive at now_ns and entering `phase`.
  void progress(std::int64_t now_ns, Phase phase) noexcept {
    phase_.store(phase);
    progress_ns_.store(now_ns);
  }
  /// The status to publish when the loop has made no progress for longer than the limit;
  /// nullopt otherwise and for a stall already reported.
  std::optional<core::PoseStatus> check(std::int64_t now_ns) noexcept {
    const std::int64_t progress = progress_ns_.load();
    if (progress == reported_ns_ || now_ns - progress <= limit_ns_) return std::nullopt;
    reported_ns_ = progress;
    trips_.fetch_add(1);
    return phase_.load() == Phase::estimating ? core::PoseStatus::fault : core::PoseStatus::lost;
  }
  std::uint64_t trips() const noexcept { return trips_.load(); }

 private:
  std::int64_t limit_ns_;
  std::atomic<std::int64_t> progress_ns_{0};
  std::atomic<Phase> phase_{Phase::acquiring};
  std::int64_t reported_ns_ = -1;  // check()'s thread only
  std::atomic<std::uint64_t> trips_{0};
};

}  // namespace edgepose::tools
