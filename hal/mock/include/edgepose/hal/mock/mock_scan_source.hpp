// SPDX-License-Identifier: Apache-2.0
/// MockScanSource: plays scripted sweeps and faults; the smallest complete ScanSource.
#pragma once

#include <vector>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/mock/mock_script.hpp"
#include "edgepose/hal/scan_source.hpp"

namespace edgepose::hal::mock {

class MockScanSource final : public ScanSource {
 public:
  struct Config {
    std::vector<std::vector<core::Point>> sweeps;  ///< the samples the script refers to
    MockScript script;
    std::size_t max_points = 0;  ///< capacity per sweep; 0 = largest sweep. Extra points dropped.
    std::size_t buffers = 4;
    std::uint8_t fields = core::kFieldXyz | core::kFieldIntensity | core::kFieldTime | core::kFieldRing;
  };
  explicit MockScanSource(Config config) : config_(std::move(config)) {}

  std::string_view backend() const noexcept override { return "mock"; }
  SourceStats stats() const noexcept override { return stats_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  core::Result<Scan> on_acquire(std::int64_t timeout_ns) noexcept override;
  core::Status on_release(const Scan& scan) noexcept override;

  Config config_;
  core::BufferPool pool_;
  std::size_t capacity_ = 0;
  std::uint64_t sequence_ = 0;
  SourceStats stats_;
};

}  // namespace edgepose::hal::mock
