// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/replay/rgbd_folder_source.hpp"

#include <array>

#include "edgepose/hal/replay/file_bytes.hpp"
#include "edgepose/hal/replay/image_file.hpp"
#include "replay_sample.hpp"

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
constexpr std::array<std::string_view, 4> kColorExtensions = {".ppm", ".png", ".jpg", ".jpeg"};
constexpr std::array<std::string_view, 2> kDepthExtensions = {".pgm", ".png"};

std::size_t align2(std::size_t n) { return n + n % 2; }
}  // namespace

core::Status RgbdFolderSource::on_configure() {
  EDGEPOSE_TRY(color_files_.open(config_.path + "/color", kColorExtensions));
  EDGEPOSE_TRY(depth_files_.open(config_.path + "/depth", kDepthExtensions));
  if (color_files_.size() != depth_files_.size()) {
    return fail(make_error(Errc::invalid_config, "replay", "%s: %zu colour images but %zu depth images",
                           config_.path.c_str(), color_files_.size(), depth_files_.size()));
  }
  color_files_.set_loop(config_.loop);
  depth_files_.set_loop(config_.loop);
  pacer_.set_rate_hz(config_.rate_hz);
  file_bytes_ = std::make_unique<std::byte[]>(config_.max_file_bytes);

  const std::string& color0 = color_files_.file(0);
  const std::string& depth0 = depth_files_.file(0);
  auto cbytes = read_file_into(color0.c_str(), {file_bytes_.get(), config_.max_file_bytes});
  if (!cbytes) return fail(cbytes.error());
  auto cinfo = decode_image({file_bytes_.get(), *cbytes}, {}, color0.c_str());
  if (!cinfo) return fail(cinfo.error());
  auto dbytes = read_file_into(depth0.c_str(), {file_bytes_.get(), config_.max_file_bytes});
  if (!dbytes) return fail(dbytes.error());
  auto dinfo = decode_image({file_bytes_.get(), *dbytes}, {}, depth0.c_str());
  if (!dinfo) return fail(dinfo.error());
  if (dinfo->format != core::PixelFormat::mono16 || dinfo->width != cinfo->width || dinfo->height != cinfo->height) {
    return fail(make_error(Errc::invalid_config, "replay", "%s: depth must be 16-bit grey of the colour image's size %ux%u",
                           depth0.c_str(), cinfo->width, cinfo->height));
  }
  PinholeIntrinsics& k = config_.intrinsics;
  if (k.fx <= 0 || k.fy <= 0) {
    return fail(make_error(Errc::invalid_config, "replay", "%s: intrinsics fx and fy must be > 0", config_.path.c_str()));
  }
  k.width = cinfo->width;
  k.height = cinfo->height;
  color_bytes_ = align2(std::size_t{cinfo->stride_bytes} * cinfo->height);
  return pool_.configure(config_.buffers, color_bytes_ + std::size_t{dinfo->stride_bytes} * dinfo->height);
}

core::Status RgbdFolderSource::on_start() {
  color_files_.rewind();
  depth_files_.rewind();
  pacer_.restart();
  return {};
}

core::Result<RgbdFrame> RgbdFolderSource::on_acquire(std::int64_t timeout_ns) noexcept {
  auto sample = ReplaySample::begin(pool_, pacer_, stats_, timeout_ns);
  if (!sample) return fail(sample.error());
  const char* color_path = color_files_.next();
  const char* depth_path = depth_files_.next();
  if (color_path == nullptr || depth_path == nullptr) {
    return fail(make_error(Errc::end_of_stream, "replay", "%s: all pairs played", config_.path.c_str()));
  }
  std::span<std::byte> buffer = sample->buffer();
  std::span<std::byte> file = {file_bytes_.get(), config_.max_file_bytes};
  auto cbytes = read_file_into(color_path, file);
  if (!cbytes) return sample->reject(cbytes.error(), last_error_);
  auto cinfo = decode_image(file.first(*cbytes), buffer.first(color_bytes_), color_path);
  if (!cinfo) return sample->reject(cinfo.error(), last_error_);
  auto dbytes = read_file_into(depth_path, file);
  if (!dbytes) return sample->reject(dbytes.error(), last_error_);
  auto dinfo = decode_image(file.first(*dbytes), buffer.subspan(color_bytes_), depth_path);
  if (!dinfo) return sample->reject(dinfo.error(), last_error_);
  if (dinfo->format != core::PixelFormat::mono16 || dinfo->width != cinfo->width || dinfo->height != cinfo->height ||
      cinfo->width != config_.intrinsics.width || cinfo->height != config_.intrinsics.height) {
    return sample->reject(make_error(Errc::corrupt_data, "replay", "%s: pair differs in size or format from the first pair",
                                     depth_path), last_error_);
  }

  core::FrameMeta meta;
  meta.sequence = sequence_++;
  meta.stamp.t_sample_ns = meta.stamp.t_host_ns = core::monotonic_now_ns();
  RgbdFrame frame;
  frame.buffer_id = sample->keep();
  frame.color = {buffer.data(), cinfo->width, cinfo->height, cinfo->stride_bytes, cinfo->format, meta};
  frame.depth = {reinterpret_cast<const std::uint16_t*>(buffer.data() + color_bytes_), dinfo->width, dinfo->height,
                 dinfo->stride_bytes, config_.depth_scale_m, meta};
  frame.intrinsics = config_.intrinsics;
  return frame;
}

core::Status RgbdFolderSource::on_release(const RgbdFrame& frame) noexcept { return pool_.release(frame.buffer_id); }

}  // namespace edgepose::hal::replay
