// SPDX-License-Identifier: Apache-2.0
/// MockPoseSink: records published poses into a fixed-capacity log; can be told to fail.
#pragma once

#include <vector>

#include "edgepose/hal/pose_sink.hpp"

namespace edgepose::hal::mock {

class MockPoseSink final : public PoseSink {
 public:
  struct Config {
    std::size_t capacity = 1024;  ///< poses kept; later ones are dropped and counted
  };
  explicit MockPoseSink(Config config) : config_(config) {}

  std::string_view backend() const noexcept override { return "mock"; }
  SinkStats stats() const noexcept override { return stats_; }

  /// What was published, in order (up to capacity).
  const std::vector<core::PoseMsg>& recorded() const noexcept { return recorded_; }
  /// Fault injection: the next `count` publish() calls fail with `code` (io_error, disconnected).
  void fail_next(std::size_t count, core::Errc code) noexcept;

 private:
  core::Status on_configure() override;
  core::Status on_publish(const core::PoseMsg& pose) noexcept override;

  Config config_;
  std::vector<core::PoseMsg> recorded_;
  std::size_t failures_left_ = 0;
  core::Errc failure_code_ = core::Errc::io_error;
  SinkStats stats_;
};

}  // namespace edgepose::hal::mock
