// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/replay/image_folder_frame_source.hpp"

#include <array>

#include "edgepose/hal/replay/file_bytes.hpp"
#include "edgepose/hal/replay/image_file.hpp"
#include "replay_sample.hpp"

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
constexpr std::array<std::string_view, 9> kImageExtensions = {".pgm", ".ppm", ".pnm", ".png",
                                                                      ".jpg", ".jpeg", ".tif", ".tiff", ".bmp"};
}  // namespace

core::Status ImageFolderFrameSource::on_configure() {
  EDGEPOSE_TRY(files_.open(config_.path, kImageExtensions));
  files_.set_loop(config_.loop);
  pacer_.set_rate_hz(config_.rate_hz);
  file_bytes_ = std::make_unique<std::byte[]>(config_.max_file_bytes);
  // The first image fixes the frame size: a folder is one camera's output.
  const std::string& first = files_.file(0);
  auto bytes = read_file_into(first.c_str(), {file_bytes_.get(), config_.max_file_bytes});
  if (!bytes) return fail(bytes.error());
  auto info = decode_image({file_bytes_.get(), *bytes}, {}, first.c_str());
  if (!info) return fail(info.error());
  return pool_.configure(config_.buffers, std::size_t{info->stride_bytes} * info->height);
}

core::Status ImageFolderFrameSource::on_start() {
  files_.rewind();
  pacer_.restart();
  return {};
}

core::Result<Frame> ImageFolderFrameSource::on_acquire(std::int64_t timeout_ns) noexcept {
  auto sample = ReplaySample::begin(pool_, pacer_, stats_, timeout_ns);
  if (!sample) return fail(sample.error());
  const char* path = files_.next();
  if (path == nullptr) return fail(make_error(Errc::end_of_stream, "replay", "%s: all images played", config_.path.c_str()));
  auto bytes = read_file_into(path, {file_bytes_.get(), config_.max_file_bytes});
  if (!bytes) return sample->reject(bytes.error(), last_error_);
  std::span<std::byte> buffer = sample->buffer();
  auto info = decode_image({file_bytes_.get(), *bytes}, buffer, path);
  if (!info) return sample->reject(info.error(), last_error_);

  Frame frame;
  frame.buffer_id = sample->keep();
  frame.image = {buffer.data(), info->width, info->height, info->stride_bytes, info->format, {}};
  frame.image.meta.sequence = sequence_++;
  frame.image.meta.stamp.t_sample_ns = frame.image.meta.stamp.t_host_ns = core::monotonic_now_ns();
  return frame;
}

core::Status ImageFolderFrameSource::on_release(const Frame& frame) noexcept { return pool_.release(frame.buffer_id); }

}  // namespace edgepose::hal::replay
