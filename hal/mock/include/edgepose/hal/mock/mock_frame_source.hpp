// SPDX-License-Identifier: Apache-2.0
/// MockFrameSource: plays scripted images and faults; the smallest complete FrameSource.
#pragma once

#include <vector>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/frame_source.hpp"
#include "edgepose/hal/mock/mock_script.hpp"

namespace edgepose::hal::mock {

/// An owned image to play: tightly packed rows.
struct MockImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  core::PixelFormat format = core::PixelFormat::mono8;
  std::vector<std::byte> pixels;  ///< width * height * bytes_per_pixel(format)
};

/// A test pattern: pixel (x, y) = (x + y + seed) mod 256 in every channel.
MockImage make_test_image(std::uint32_t width, std::uint32_t height, core::PixelFormat format, unsigned seed);

class MockFrameSource final : public FrameSource {
 public:
  struct Config {
    std::vector<MockImage> images;
    MockScript script;
    std::size_t buffers = 4;
  };
  explicit MockFrameSource(Config config) : config_(std::move(config)) {}

  std::string_view backend() const noexcept override { return "mock"; }
  SourceStats stats() const noexcept override { return stats_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  core::Result<Frame> on_acquire(std::int64_t timeout_ns) noexcept override;
  core::Status on_release(const Frame& frame) noexcept override;

  Config config_;
  core::BufferPool pool_;
  std::uint64_t sequence_ = 0;
  SourceStats stats_;
};

}  // namespace edgepose::hal::mock
