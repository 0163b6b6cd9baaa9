// SPDX-License-Identifier: Apache-2.0
// The steps every replay source's acquire() shares: take a buffer, keep the pace, and on a bad
// file give the buffer back and count it. Private to hal/replay.
#pragma once

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/replay/file_sequence.hpp"
#include "edgepose/hal/source_stats.hpp"

namespace edgepose::hal::replay {

/// One sample being produced: its buffer is returned unless the caller keeps() it.
class ReplaySample {
 public:
  /// Takes a buffer first (busy when all are lent: nothing consumed, nothing lost), then waits
  /// for the pace (timeout). Failures are counted in `stats`.
  static core::Result<ReplaySample> begin(core::BufferPool& pool, ReplayPacer& pacer, SourceStats& stats,
                                          std::int64_t timeout_ns) noexcept;
  ReplaySample(ReplaySample&& other) noexcept : pool_(other.pool_), stats_(other.stats_), id_(other.id_), kept_(other.kept_) {
    other.kept_ = true;
  }
  ReplaySample(const ReplaySample&) = delete;
  ReplaySample& operator=(const ReplaySample&) = delete;
  ReplaySample& operator=(ReplaySample&&) = delete;
  ~ReplaySample();

  std::uint32_t id() const noexcept { return id_; }
  std::span<std::byte> buffer() noexcept { return pool_->buffer(id_); }
  /// The sample is good: the buffer goes to the consumer, the delivery is counted.
  std::uint32_t keep() noexcept;
  /// The file was bad: count it, remember the error for the runner's report, pass it on.
  tl::unexpected<core::Error> reject(const core::Error& error, core::Error& last_error) noexcept;

 private:
  ReplaySample(core::BufferPool& pool, SourceStats& stats, std::uint32_t id) noexcept : pool_(&pool), stats_(&stats), id_(id) {}
  core::BufferPool* pool_;
  SourceStats* stats_;
  std::uint32_t id_;
  bool kept_ = false;
};

}  // namespace edgepose::hal::replay
