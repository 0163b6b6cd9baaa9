// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/lidar/sweep_assembler.hpp"

#include <algorithm>
#include <numbers>

namespace edgepose::hal::lidar {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

// `a` in [0, 2 pi).
float wrap_angle(float a) noexcept {
  while (a < 0) a += kTwoPi;
  while (a >= kTwoPi) a -= kTwoPi;
  return a;
}
}  // namespace

core::Status SweepAssembler::configure(const Config& config) {
  if (config.max_returns_per_packet == 0 || !(config.cut_azimuth_deg >= 0 && config.cut_azimuth_deg < 360)) {
    return fail(make_error(Errc::invalid_config, "sweep_assembler", "cut_azimuth_deg %g must be in [0, 360) and max_returns_per_packet > 0",
                           config.cut_azimuth_deg));
  }
  config_ = config;
  cut_rad_ = static_cast<float>(config.cut_azimuth_deg * std::numbers::pi / 180.0);
  carry_ = std::make_unique<LidarReturn[]>(config.max_returns_per_packet);
  reset();
  return {};
}

void SweepAssembler::reset() noexcept {
  carried_ = 0;
  carry_dropped_ = 0;
  out_ = {};
  stored_ = seen_ = 0;
  dropped_ = 0;
  have_previous_return_ = false;
  have_previous_packet_ = false;
}

void SweepAssembler::begin(std::span<core::Point> out) noexcept {
  out_ = out;
  stored_ = seen_ = 0;
  dropped_ = carry_dropped_;
  carry_dropped_ = 0;
  for (std::size_t i = 0; i < carried_; ++i) {
    (void)crosses_cut(carry_[i]);  // only updates the reference for the next cut
    push(carry_[i]);
  }
  carried_ = 0;
}

bool SweepAssembler::crosses_cut(const LidarReturn& r) noexcept {
  bool cut = false;
  const float rel = wrap_angle(r.azimuth_rad - cut_rad_);
  if (have_previous_return_) {
    // Azimuth: the angle past the cut drops by more than half a turn (it wrapped); small steps
    // back (dual-return pairs, jitter) are not a new revolution.
    cut = config_.cut == SweepCut::frame_id ? r.frame_id != previous_frame_ : previous_rel_rad_ - rel > std::numbers::pi_v<float>;
  }
  have_previous_return_ = true;
  previous_rel_rad_ = rel;
  previous_frame_ = r.frame_id;
  return cut;
}

void SweepAssembler::push(const LidarReturn& r) noexcept {
  if (seen_++ == 0) t0_ns_ = r.t_ns;
  if (stored_ >= out_.size()) {
    ++dropped_;
    return;
  }
  std::int64_t dt_ns = r.t_ns - t0_ns_;
  if (dt_ns < 0 && config_.time_wrap_ns > 0) dt_ns += config_.time_wrap_ns;
  core::Point& p = out_[stored_++];
  p.x_m = r.x_m;
  p.y_m = r.y_m;
  p.z_m = r.z_m;
  p.intensity = r.intensity;
  p.t_rel_s = static_cast<float>(static_cast<double>(dt_ns) * 1e-9);
  p.ring = r.ring;
}

void SweepAssembler::carry(std::span<const LidarReturn> rest) noexcept {
  carried_ = std::min(rest.size(), config_.max_returns_per_packet);
  std::copy_n(rest.begin(), carried_, carry_.get());
  carry_dropped_ = rest.size() - carried_;
}

bool SweepAssembler::add(std::span<const LidarReturn> returns, const PacketInfo& info) noexcept {
  bool restarted = false;
  if (info.timed) {
    if (have_previous_packet_) {
      std::int64_t delta = info.t_first_ns - previous_next_ns_;
      if (config_.time_wrap_ns > 0) {
        delta %= config_.time_wrap_ns;
        if (delta > config_.time_wrap_ns / 2) delta -= config_.time_wrap_ns;
        if (delta <= -config_.time_wrap_ns / 2) delta += config_.time_wrap_ns;
      }
      const std::int64_t tolerance = std::max<std::int64_t>(1, (info.t_next_ns - info.t_first_ns) / 2);
      if (delta > tolerance || delta < -tolerance) ++packet_gaps_;
      restarted = delta < -tolerance;
    }
    have_previous_packet_ = true;
    previous_next_ns_ = info.t_next_ns;
  }
  if (restarted && seen_ > 0) {
    have_previous_return_ = false;
    carry(returns);
    return true;
  }
  for (std::size_t i = 0; i < returns.size(); ++i) {
    if (crosses_cut(returns[i]) && seen_ > 0) {
      carry(returns.subspan(i));
      return true;
    }
    push(returns[i]);
  }
  return false;
}

SweepAssembler::Sweep SweepAssembler::finish() noexcept {
  const Sweep sweep{stored_, t0_ns_, dropped_};
  out_ = {};
  stored_ = seen_ = 0;
  dropped_ = 0;
  return sweep;
}

}  // namespace edgepose::hal::lidar
