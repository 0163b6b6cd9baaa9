// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_frame_source.hpp"

#include <algorithm>
#include <cstring>

namespace edgepose::hal::mock {

using core::Errc;
using core::fail;
using core::make_error;

MockImage make_test_image(std::uint32_t width, std::uint32_t height, core::PixelFormat format, unsigned seed) {
  MockImage image{width, height, format, {}};
  const std::size_t bpp = core::bytes_per_pixel(format);
  image.pixels.resize(std::size_t{width} * height * bpp);
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      for (std::size_t c = 0; c < bpp; ++c) {
        image.pixels[(std::size_t{y} * width + x) * bpp + c] = static_cast<std::byte>((x + y + seed) & 0xFFU);
      }
    }
  }
  return image;
}

core::Status MockFrameSource::on_configure() {
  if (config_.images.empty() || config_.script.max_sample() >= config_.images.size()) {
    return fail(make_error(Errc::invalid_config, "mock_frame", "script refers to image %zu of %zu",
                           config_.script.max_sample(), config_.images.size()));
  }
  std::size_t bytes = 1;
  for (const MockImage& im : config_.images) {
    if (im.pixels.size() != std::size_t{im.width} * im.height * core::bytes_per_pixel(im.format)) {
      return fail(make_error(Errc::invalid_config, "mock_frame", "image %ux%u has %zu bytes", im.width,
                             im.height, im.pixels.size()));
    }
    bytes = std::max(bytes, im.pixels.size());
  }
  return pool_.configure(config_.buffers, bytes);
}

core::Status MockFrameSource::on_start() {
  config_.script.rewind();
  return {};
}

core::Result<Frame> MockFrameSource::on_acquire(std::int64_t /*timeout_ns*/) noexcept {
  auto turn = config_.script.begin(pool_, stats_, "mock_frame");
  if (!turn) return fail(turn.error());
  const MockImage& im = config_.images[turn->sample];
  std::byte* dst = pool_.buffer(turn->buffer_id).data();
  std::memcpy(dst, im.pixels.data(), im.pixels.size());
  config_.script.delivered(stats_);

  Frame frame;
  frame.buffer_id = turn->buffer_id;
  frame.image = {dst, im.width, im.height, static_cast<std::uint32_t>(im.width * core::bytes_per_pixel(im.format)),
                 im.format, {}};
  frame.image.meta.sequence = sequence_++;
  frame.image.meta.stamp.t_sample_ns = frame.image.meta.stamp.t_host_ns = core::monotonic_now_ns();
  return frame;
}

core::Status MockFrameSource::on_release(const Frame& frame) noexcept { return pool_.release(frame.buffer_id); }

}  // namespace edgepose::hal::mock
