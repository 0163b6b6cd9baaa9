// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/replay/file_scan_source.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "edgepose/hal/replay/file_bytes.hpp"
#include "replay_sample.hpp"

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;
using core::Point;

namespace {
// Widest point record a binary_compressed PCD may hold per point (x y z as doubles plus
// a handful of extra fields); sizes the decompression scratch.
constexpr std::size_t kMaxBytesPerPoint = 64;
}  // namespace

std::string_view FileScanSource::backend() const noexcept {
  if (!config_.format) return "replay";
  switch (*config_.format) {
    case CloudFormat::kitti_bin: return "replay-kitti";
    case CloudFormat::pcd: return "replay-pcd";
    case CloudFormat::ply: return "replay-ply";
  }
  return "replay";
}

core::Status FileScanSource::on_configure() {
  if (config_.max_points == 0 || config_.max_file_bytes == 0) {
    return fail(make_error(Errc::invalid_config, "replay", "%s: max_points and max_file_bytes must be > 0",
                           config_.path.c_str()));
  }
  // Index i of kExtensions is the extension of CloudFormat i; no format means any of them.
  static constexpr std::array<std::string_view, 3> kExtensions = {".bin", ".pcd", ".ply"};
  const std::span<const std::string_view> wanted =
      config_.format ? std::span(kExtensions).subspan(static_cast<std::size_t>(*config_.format), 1) : std::span(kExtensions);
  EDGEPOSE_TRY(files_.open(config_.path, wanted));
  files_.set_loop(config_.loop);
  EDGEPOSE_TRY(load_sweep_times());
  pacer_.set_rate_hz(config_.rate_hz);
  file_bytes_ = std::make_unique<std::byte[]>(config_.max_file_bytes);
  scratch_bytes_ = config_.max_points * kMaxBytesPerPoint;
  scratch_ = std::make_unique<std::byte[]>(scratch_bytes_);
  return pool_.configure(config_.buffers, config_.max_points * sizeof(Point));
}

core::Status FileScanSource::load_sweep_times() {
  sweep_times_ns_.clear();
  const std::filesystem::path folder(config_.path);
  for (const auto& candidate : {folder / "times.txt", folder.parent_path() / "times.txt"}) {
    std::ifstream in(candidate);
    if (!in || !std::filesystem::is_directory(folder)) continue;
    for (double t; in >> t;) sweep_times_ns_.push_back(static_cast<std::int64_t>(std::llround(t * 1e9)));
    if (sweep_times_ns_.size() != files_.size()) {
      return fail(make_error(Errc::invalid_config, "replay", "%s: %zu times for %zu sweeps", candidate.c_str(),
                             sweep_times_ns_.size(), files_.size()));
    }
    return {};
  }
  return {};
}

core::Status FileScanSource::on_start() {
  files_.rewind();
  pacer_.restart();
  return {};
}

core::Result<Scan> FileScanSource::on_acquire(std::int64_t timeout_ns) noexcept {
  auto sample = ReplaySample::begin(pool_, pacer_, stats_, timeout_ns);
  if (!sample) return fail(sample.error());
  const char* path = files_.next();
  if (path == nullptr) return fail(make_error(Errc::end_of_stream, "replay", "%s: all files played", config_.path.c_str()));
  auto bytes = read_file_into(path, {file_bytes_.get(), config_.max_file_bytes});
  if (!bytes) return sample->reject(bytes.error(), last_error_);
  const auto format = config_.format ? config_.format : cloud_format_from_path(path);
  if (!format) return sample->reject(make_error(Errc::unsupported, "replay", "%s: unknown point-cloud extension", path), last_error_);
  auto* points = reinterpret_cast<Point*>(sample->buffer().data());
  auto parsed = parse_point_cloud(*format, {file_bytes_.get(), *bytes}, {points, config_.max_points},
                                  {scratch_.get(), scratch_bytes_}, path);
  if (!parsed) return sample->reject(parsed.error(), last_error_);
  stats_.points_dropped += parsed->points_dropped;

  Scan scan;
  scan.buffer_id = sample->keep();
  scan.view.points = {points, parsed->points_stored};
  scan.view.fields = parsed->fields;
  scan.view.meta.sequence = sequence_++;
  scan.view.meta.stamp.t_host_ns = core::monotonic_now_ns();
  // Files replay their recorded time when they have one; else 0 on the replay time base, so that
  // estimators fall back to their nominal sweep period instead of trusting read times.
  scan.view.meta.stamp.base = core::TimeBase::replay;
  scan.view.meta.stamp.t_sample_ns = sweep_times_ns_.empty() ? 0 : sweep_times_ns_[files_.last_index()];
  return scan;
}

core::Status FileScanSource::on_release(const Scan& scan) noexcept { return pool_.release(scan.buffer_id); }

}  // namespace edgepose::hal::replay
