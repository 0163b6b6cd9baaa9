// SPDX-License-Identifier: Apache-2.0
/// PacketScanSource: the half every packet-fed lidar ScanSource shares (decode, assemble, lend sweeps).
#pragma once

#include <memory>
#include <optional>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/lidar/decoder_factory.hpp"
#include "edgepose/hal/lidar/sweep_assembler.hpp"
#include "edgepose/hal/scan_source.hpp"

namespace edgepose::hal::lidar {

/// Settings every packet-fed source has.
struct PacketSourceOptions {
  DecoderConfig decoder;
  std::size_t max_points = 131072;  ///< per sweep; more are dropped and counted
  std::size_t buffers = 4;          ///< sweeps the consumer may hold at once (2 .. 64)
  double cut_azimuth_deg = 0;       ///< Velodyne: azimuth where a sweep begins, [0, 360)
};

/// Packet-level health, beyond SourceStats.
struct LidarStats {
  std::uint64_t packets = 0;            ///< decoded
  std::uint64_t corrupt_packets = 0;    ///< rejected by the decoder (size, flags, ids): skipped
  std::uint64_t packet_gaps = 0;        ///< discontinuities in packet time (lost, late or restarted)
  std::uint64_t empty_returns = 0;      ///< zero range: no echo
  std::uint64_t discarded_returns = 0;  ///< the other return of a dual-return pair
  std::uint64_t invalid_columns = 0;    ///< columns the sensor flagged invalid
};

/// Implements acquire/release for a transport (a capture file, a socket) that yields packets.
/// acquire() first takes a pool buffer (busy when all are lent: nothing consumed), then reads
/// packets into it until a sweep ends; a sweep in progress survives a timeout. Bad packets are
/// skipped and counted (stats().corrupt), packet gaps go to stats().dropped. Sweeps carry
/// xyz, intensity, time (t_rel_s from the first point) and ring, stamped with sensor time.
class PacketScanSource : public ScanSource {
 public:
  SourceStats stats() const noexcept override;
  LidarStats lidar_stats() const noexcept;
  /// The last packet or transport error (for the runner's one-line report).
  const core::Error& last_error() const noexcept { return last_error_; }

 protected:
  explicit PacketScanSource(const PacketSourceOptions& options) : options_(options) {}

  enum class ReadKind : std::uint8_t {
    packet,        ///< `bytes` holds one payload, valid until the next call
    stream_break,  ///< the stream restarts (a replay loops): the sweep in progress ends here
    timeout,       ///< nothing by the deadline
    end,           ///< no more packets, ever
  };
  struct Read {
    ReadKind kind = ReadKind::end;
    std::span<const std::byte> bytes;
  };

  /// Opens the transport for `decoder`'s packets (allocating). Errors: the backend's.
  virtual core::Status configure_transport(const PacketDecoder& decoder) = 0;
  /// Rewinds or resets the transport for a new run. Errors: the backend's.
  virtual core::Status start_transport() = 0;
  /// The next packet by `deadline_ns` (host monotonic). Errors: transport failures (io_error,
  /// truncated capture); they are counted as corrupt and passed to the caller of acquire().
  virtual core::Result<Read> next_packet(std::int64_t deadline_ns) noexcept = 0;

 private:
  core::Status on_configure() final;
  core::Status on_start() final;
  core::Result<Scan> on_acquire(std::int64_t timeout_ns) noexcept final;
  core::Status on_release(const Scan& scan) noexcept final;
  Scan deliver() noexcept;
  std::span<core::Point> points(std::uint32_t id) noexcept;
  void drop_filling() noexcept;

  PacketSourceOptions options_;
  std::unique_ptr<PacketDecoder> decoder_;
  std::unique_ptr<LidarReturn[]> returns_;
  SweepAssembler assembler_;
  core::BufferPool pool_;
  std::optional<std::uint32_t> filling_;  // the buffer the sweep in progress goes into
  std::uint64_t sequence_ = 0;
  core::Error last_error_;
  SourceStats stats_;
  LidarStats lidar_;
};

}  // namespace edgepose::hal::lidar
