// SPDX-License-Identifier: Apache-2.0
/// SweepAssembler: collects decoded returns into fixed-capacity sweeps, cut at an azimuth or a frame change.
#pragma once

#include <memory>

#include "edgepose/core/views.hpp"
#include "edgepose/hal/lidar/packet_decoder.hpp"

namespace edgepose::hal::lidar {

/// Fills a caller's point buffer with one sweep at a time. A sweep ends at the first return past
/// the cut (the azimuth crossing `cut_azimuth_deg`, or a new frame id) or before a packet whose
/// time runs backwards (a restarted sensor or replay); the rest of that packet is carried into the
/// next sweep. Points get t_rel_s relative to the sweep's first point and their ring. Points
/// beyond the buffer are dropped and counted; packets whose time does not follow the previous
/// packet's are counted as gaps. configure() allocates the carry buffer; the rest never does.
class SweepAssembler {
 public:
  struct Config {
    SweepCut cut = SweepCut::azimuth;
    double cut_azimuth_deg = 0;             ///< [0, 360): where an azimuth-cut sweep begins
    std::int64_t time_wrap_ns = 0;          ///< period of the sensor's time stamps, 0 if they never wrap
    std::size_t max_returns_per_packet = 0;  ///< sizes the carry buffer (PacketDecoder::max_returns_per_packet)
  };

  /// What a finished sweep holds.
  struct Sweep {
    std::size_t points = 0;          ///< stored in the buffer given to begin()
    std::int64_t t_sample_ns = 0;    ///< sensor time of the first point
    std::uint64_t points_dropped = 0;  ///< returns that did not fit
  };

  /// Errors: invalid_config (max_returns_per_packet 0, cut angle outside [0, 360)).
  core::Status configure(const Config& config);
  /// Forgets the sweep in progress, the carried returns and the previous packet (a new stream).
  void reset() noexcept;
  /// Starts a sweep into `out`; the returns carried from the packet that ended the last one go first.
  void begin(std::span<core::Point> out) noexcept;
  /// Adds one packet's returns (in time order). True when the sweep ended in or before this
  /// packet; what follows the cut is carried to the next sweep.
  bool add(std::span<const LidarReturn> returns, const PacketInfo& info) noexcept;
  /// Closes the sweep in progress.
  Sweep finish() noexcept;

  /// True while the sweep in progress has no returns (stored or dropped).
  bool empty() const noexcept { return seen_ == 0; }
  std::size_t carried() const noexcept { return carried_; }
  /// Packets whose first firing did not follow the previous packet's last (lost or reordered packets).
  std::uint64_t packet_gaps() const noexcept { return packet_gaps_; }

 private:
  bool crosses_cut(const LidarReturn& r) noexcept;
  void push(const LidarReturn& r) noexcept;
  void carry(std::span<const LidarReturn> rest) noexcept;

  Config config_;
  float cut_rad_ = 0;
  std::unique_ptr<LidarReturn[]> carry_;
  std::size_t carried_ = 0;
  std::uint64_t carry_dropped_ = 0;
  std::span<core::Point> out_;
  std::size_t stored_ = 0;
  std::size_t seen_ = 0;
  std::uint64_t dropped_ = 0;
  std::int64_t t0_ns_ = 0;
  bool have_previous_return_ = false;
  float previous_rel_rad_ = 0;
  std::uint16_t previous_frame_ = 0;
  bool have_previous_packet_ = false;
  std::int64_t previous_next_ns_ = 0;
  std::uint64_t packet_gaps_ = 0;
};

}  // namespace edgepose::hal::lidar
