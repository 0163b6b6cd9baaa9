// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/pcap_scan_source.hpp"

#include "edgepose/hal/clock.hpp"

namespace edgepose::hal::lidar {

core::Status PcapScanSource::configure_transport(const PacketDecoder& decoder) {
  port_ = config_.port.value_or(decoder.default_port());
  return reader_.open(config_.path);
}

core::Status PcapScanSource::start_transport() {
  pending_.reset();
  passes_done_ = 0;
  pass_t0_ns_.reset();
  return reader_.rewind();
}

core::Result<PacketScanSource::Read> PcapScanSource::next_packet(std::int64_t deadline_ns) noexcept {
  if (!pending_) {
    auto datagram = reader_.next(port_);
    if (!datagram) {
      if (datagram.error().code != core::Errc::end_of_stream) return core::fail(datagram.error());
      ++passes_done_;
      if (config_.passes != 0 && passes_done_ >= config_.passes) return Read{ReadKind::end, {}};
      EDGEPOSE_TRY(reader_.rewind());
      pass_t0_ns_.reset();
      return Read{ReadKind::stream_break, {}};
    }
    pending_ = *datagram;
  }
  if (config_.pace == Pace::recorded) {
    SteadyClock clock;
    if (!pass_t0_ns_) {
      pass_t0_ns_ = pending_->t_ns;
      pass_host0_ns_ = clock.now_ns();
    }
    const std::int64_t due_ns = pass_host0_ns_ + (pending_->t_ns - *pass_t0_ns_);
    if (due_ns > deadline_ns) {
      clock.sleep_until_ns(deadline_ns);
      return Read{ReadKind::timeout, {}};
    }
    clock.sleep_until_ns(due_ns);
  }
  const Read read{ReadKind::packet, pending_->payload};
  pending_.reset();
  return read;
}

}  // namespace edgepose::hal::lidar
