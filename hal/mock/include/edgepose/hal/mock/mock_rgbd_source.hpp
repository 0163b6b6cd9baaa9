// SPDX-License-Identifier: Apache-2.0
/// MockRgbdSource: plays scripted colour + depth pairs and faults.
#pragma once

#include <vector>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/mock/mock_frame_source.hpp"
#include "edgepose/hal/rgbd_source.hpp"

namespace edgepose::hal::mock {

struct MockRgbdPair {
  MockImage color;                   ///< rgb8
  std::vector<std::uint16_t> depth;  ///< color.width * color.height samples, mm
};

/// A fronto-parallel plane at depth_mm with a test-pattern colour image.
MockRgbdPair make_test_rgbd(std::uint32_t width, std::uint32_t height, std::uint16_t depth_mm, unsigned seed);

class MockRgbdSource final : public RgbdSource {
 public:
  struct Config {
    std::vector<MockRgbdPair> pairs;
    MockScript script;
    PinholeIntrinsics intrinsics;
    std::size_t buffers = 4;
  };
  explicit MockRgbdSource(Config config) : config_(std::move(config)) {}

  std::string_view backend() const noexcept override { return "mock"; }
  SourceStats stats() const noexcept override { return stats_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  core::Result<RgbdFrame> on_acquire(std::int64_t timeout_ns) noexcept override;
  core::Status on_release(const RgbdFrame& frame) noexcept override;

  Config config_;
  core::BufferPool pool_;
  std::size_t color_bytes_ = 0;
  std::uint64_t sequence_ = 0;
  SourceStats stats_;
};

}  // namespace edgepose::hal::mock
