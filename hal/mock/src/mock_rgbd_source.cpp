// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_rgbd_source.hpp"

#include <algorithm>
#include <cstring>

namespace edgepose::hal::mock {

using core::Errc;
using core::fail;
using core::make_error;

MockRgbdPair make_test_rgbd(std::uint32_t width, std::uint32_t height, std::uint16_t depth_mm, unsigned seed) {
  return {make_test_image(width, height, core::PixelFormat::rgb8, seed),
          std::vector<std::uint16_t>(std::size_t{width} * height, depth_mm)};
}

core::Status MockRgbdSource::on_configure() {
  if (config_.pairs.empty() || config_.script.max_sample() >= config_.pairs.size()) {
    return fail(make_error(Errc::invalid_config, "mock_rgbd", "script refers to pair %zu of %zu",
                           config_.script.max_sample(), config_.pairs.size()));
  }
  const MockImage& first = config_.pairs.front().color;
  for (const MockRgbdPair& p : config_.pairs) {
    if (p.color.width != first.width || p.color.height != first.height ||
        p.color.format != core::PixelFormat::rgb8 || p.depth.size() != std::size_t{first.width} * first.height ||
        p.color.pixels.size() != std::size_t{first.width} * first.height * 3) {
      return fail(make_error(Errc::invalid_config, "mock_rgbd",
                             "every pair must be rgb8 %ux%u with a depth map of the same size", first.width,
                             first.height));
    }
  }
  color_bytes_ = first.pixels.size();
  // One buffer holds the colour image followed by the depth map (both 2-byte aligned).
  return pool_.configure(config_.buffers, color_bytes_ + color_bytes_ % 2 + config_.pairs.front().depth.size() * 2);
}

core::Status MockRgbdSource::on_start() {
  config_.script.rewind();
  return {};
}

core::Result<RgbdFrame> MockRgbdSource::on_acquire(std::int64_t /*timeout_ns*/) noexcept {
  auto turn = config_.script.begin(pool_, stats_, "mock_rgbd");
  if (!turn) return fail(turn.error());
  const MockRgbdPair& pair = config_.pairs[turn->sample];
  std::byte* color = pool_.buffer(turn->buffer_id).data();
  std::byte* depth = color + color_bytes_ + color_bytes_ % 2;
  std::memcpy(color, pair.color.pixels.data(), color_bytes_);
  std::memcpy(depth, pair.depth.data(), pair.depth.size() * 2);
  config_.script.delivered(stats_);

  const std::uint32_t w = pair.color.width;
  const std::uint32_t h = pair.color.height;
  core::FrameMeta meta;
  meta.sequence = sequence_++;
  meta.stamp.t_sample_ns = meta.stamp.t_host_ns = core::monotonic_now_ns();
  RgbdFrame frame;
  frame.buffer_id = turn->buffer_id;
  frame.color = {color, w, h, w * 3, core::PixelFormat::rgb8, meta};
  frame.depth = {reinterpret_cast<const std::uint16_t*>(depth), w, h, w * 2, 0.001f, meta};
  frame.intrinsics = config_.intrinsics;
  return frame;
}

core::Status MockRgbdSource::on_release(const RgbdFrame& frame) noexcept { return pool_.release(frame.buffer_id); }

}  // namespace edgepose::hal::mock
