// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_scan_source.hpp"

#include <algorithm>

namespace edgepose::hal::mock {

using core::Errc;
using core::fail;
using core::make_error;
using core::Point;

core::Status MockScanSource::on_configure() {
  if (config_.sweeps.empty() || config_.script.max_sample() >= config_.sweeps.size()) {
    return fail(make_error(Errc::invalid_config, "mock_scan", "script refers to sweep %zu of %zu",
                           config_.script.max_sample(), config_.sweeps.size()));
  }
  capacity_ = config_.max_points;
  if (capacity_ == 0) {
    for (const auto& sweep : config_.sweeps) capacity_ = std::max(capacity_, sweep.size());
  }
  return pool_.configure(config_.buffers, std::max<std::size_t>(capacity_, 1) * sizeof(Point));
}

core::Status MockScanSource::on_start() {
  config_.script.rewind();
  return {};
}

core::Result<Scan> MockScanSource::on_acquire(std::int64_t /*timeout_ns*/) noexcept {
  auto turn = config_.script.begin(pool_, stats_, "mock_scan");
  if (!turn) return fail(turn.error());
  const auto& sweep = config_.sweeps[turn->sample];
  auto* points = reinterpret_cast<Point*>(pool_.buffer(turn->buffer_id).data());
  const std::size_t n = std::min(sweep.size(), capacity_);
  std::copy_n(sweep.begin(), n, points);
  stats_.points_dropped += sweep.size() - n;
  config_.script.delivered(stats_);

  Scan scan;
  scan.buffer_id = turn->buffer_id;
  scan.view.points = {points, n};
  scan.view.fields = config_.fields;
  scan.view.meta.sequence = sequence_++;
  scan.view.meta.stamp.t_sample_ns = scan.view.meta.stamp.t_host_ns = core::monotonic_now_ns();
  return scan;
}

core::Status MockScanSource::on_release(const Scan& scan) noexcept { return pool_.release(scan.buffer_id); }

}  // namespace edgepose::hal::mock
