// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/packet_scan_source.hpp"

#include <limits>

namespace edgepose::hal::lidar {

using core::Errc;
using core::fail;
using core::make_error;

SourceStats PacketScanSource::stats() const noexcept {
  SourceStats s = stats_;
  s.dropped = assembler_.packet_gaps();
  return s;
}

LidarStats PacketScanSource::lidar_stats() const noexcept {
  LidarStats s = lidar_;
  s.packet_gaps = assembler_.packet_gaps();
  return s;
}

core::Status PacketScanSource::on_configure() {
  if (options_.max_points == 0 || options_.buffers < 2) {
    return fail(make_error(Errc::invalid_config, "lidar", "max_points must be > 0 and buffers >= 2 (got %zu, %zu)", options_.max_points,
                           options_.buffers));
  }
  filling_.reset();
  auto decoder = make_decoder(options_.decoder);
  if (!decoder) return fail(decoder.error());
  decoder_ = std::move(*decoder);
  returns_ = std::make_unique<LidarReturn[]>(decoder_->max_returns_per_packet());
  EDGEPOSE_TRY(assembler_.configure({decoder_->sweep_cut(), options_.cut_azimuth_deg, decoder_->time_wrap_ns(),
                                     decoder_->max_returns_per_packet()}));
  EDGEPOSE_TRY(pool_.configure(options_.buffers, options_.max_points * sizeof(core::Point)));
  return configure_transport(*decoder_);
}

core::Status PacketScanSource::on_start() {
  drop_filling();
  assembler_.reset();
  return start_transport();
}

void PacketScanSource::drop_filling() noexcept {
  if (filling_) (void)pool_.release(*filling_);
  filling_.reset();
}

std::span<core::Point> PacketScanSource::points(std::uint32_t id) noexcept {
  return {reinterpret_cast<core::Point*>(pool_.buffer(id).data()), options_.max_points};
}

core::Result<Scan> PacketScanSource::on_acquire(std::int64_t timeout_ns) noexcept {
  // Take the buffer before reading anything, so a busy pool loses no packet.
  if (!filling_) {
    auto id = pool_.acquire();
    if (!id) {
      ++stats_.busy;
      return fail(id.error());
    }
    filling_ = *id;
    assembler_.begin(points(*id));
  }
  const std::int64_t now = core::monotonic_now_ns();
  const std::int64_t deadline = timeout_ns > std::numeric_limits<std::int64_t>::max() - now ? std::numeric_limits<std::int64_t>::max()
                                                                                              : now + timeout_ns;
  for (;;) {
    auto read = next_packet(deadline);
    if (!read) {
      ++stats_.corrupt;
      last_error_ = read.error();
      return fail(read.error());
    }
    switch (read->kind) {
      case ReadKind::timeout:
        ++stats_.timeouts;
        return fail(make_error(Errc::timeout, "lidar", "%s: no sweep completed within %lld ms", backend().data(),
                               static_cast<long long>(timeout_ns / core::kNsPerMs)));
      case ReadKind::end:
        if (!assembler_.empty()) return deliver();
        drop_filling();
        return fail(make_error(Errc::end_of_stream, "lidar", "%s: no more packets", backend().data()));
      case ReadKind::stream_break: {
        if (assembler_.empty()) {
          assembler_.reset();
          assembler_.begin(points(*filling_));
          continue;
        }
        Scan scan = deliver();
        assembler_.reset();
        return scan;
      }
      case ReadKind::packet: break;
    }
    auto info = decoder_->decode(read->bytes, {returns_.get(), decoder_->max_returns_per_packet()});
    if (!info) {
      ++stats_.corrupt;
      ++lidar_.corrupt_packets;
      last_error_ = info.error();
      continue;
    }
    ++lidar_.packets;
    lidar_.empty_returns += info->empty_returns;
    lidar_.discarded_returns += info->discarded_returns;
    lidar_.invalid_columns += info->invalid_columns;
    if (assembler_.add({returns_.get(), info->returns}, *info)) return deliver();
  }
}

Scan PacketScanSource::deliver() noexcept {
  const SweepAssembler::Sweep sweep = assembler_.finish();
  Scan scan;
  scan.buffer_id = *filling_;
  filling_.reset();
  scan.view.points = points(scan.buffer_id).first(sweep.points);
  scan.view.fields = static_cast<std::uint8_t>(core::kFieldXyz | core::kFieldIntensity | core::kFieldTime | core::kFieldRing);
  scan.view.meta.sequence = sequence_++;
  scan.view.meta.stamp.t_sample_ns = sweep.t_sample_ns;
  scan.view.meta.stamp.t_host_ns = core::monotonic_now_ns();
  scan.view.meta.stamp.base = core::TimeBase::sensor;
  ++stats_.delivered;
  stats_.points_dropped += sweep.points_dropped;
  return scan;
}

core::Status PacketScanSource::on_release(const Scan& scan) noexcept { return pool_.release(scan.buffer_id); }

}  // namespace edgepose::hal::lidar
