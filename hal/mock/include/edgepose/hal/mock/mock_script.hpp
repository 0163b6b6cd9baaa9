// SPDX-License-Identifier: Apache-2.0
/// MockScript: the scripted sequence of samples and faults every mock source plays.
#pragma once

#include <cstddef>
#include <vector>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/hal/source_stats.hpp"

namespace edgepose::hal::mock {

enum class MockStepKind : std::uint8_t {
  sample,      ///< deliver sample number `sample`
  timeout,     ///< acquire() returns timeout
  disconnect,  ///< acquire() returns disconnected; the next sample counts a reconnect
  corrupt,     ///< acquire() returns corrupt_data (a malformed packet or file)
};

struct MockStep {
  MockStepKind kind = MockStepKind::sample;
  std::size_t sample = 0;
};

/// A list of steps played in order, optionally looping. Built before configure(); playing
/// it never allocates.
class MockScript {
 public:
  MockScript() = default;
  MockScript(std::vector<MockStep> steps, bool loop) : steps_(std::move(steps)), loop_(loop) {}
  /// Samples 0..n-1 in order, no faults.
  static MockScript samples(std::size_t n, bool loop = false);

  /// Plays the next step: the sample index to deliver, or the error acquire() reports
  /// (timeout, disconnected, corrupt_data, end_of_stream), already counted in `stats`.
  core::Result<std::size_t> play(SourceStats& stats, const char* where) noexcept;
  struct Turn {
    std::uint32_t buffer_id;  ///< the pool buffer to fill
    std::size_t sample;       ///< the sample to copy into it
  };
  /// What every mock source's acquire() starts with: take a pool buffer (busy when all are
  /// lent, before any step is consumed), then play(). On an error the buffer is back in the pool.
  core::Result<Turn> begin(core::BufferPool& pool, SourceStats& stats, const char* where) noexcept;
  /// Counts a delivered sample (and a reconnect if a disconnect came before it).
  void delivered(SourceStats& stats) noexcept;
  void rewind() noexcept { position_ = 0; }

  /// Largest sample index used, for sizing buffers at configure time.
  std::size_t max_sample() const noexcept;

 private:
  std::vector<MockStep> steps_;
  bool loop_ = false;
  std::size_t position_ = 0;
  bool disconnected_ = false;
};

}  // namespace edgepose::hal::mock
