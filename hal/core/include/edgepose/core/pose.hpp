// SPDX-License-Identifier: Apache-2.0
/// PoseMsg: what every estimator publishes and every sink encodes.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <cstdint>
#include <string_view>

namespace edgepose::core {

/// Why a consumer may or may not use a pose. Only `ok` and `degenerate` carry a usable pose.
enum class PoseStatus : std::uint8_t {
  ok = 0,          ///< fresh, well-constrained estimate
  no_target = 1,   ///< the sensor works but the target is not in view
  degenerate = 2,  ///< estimate is fresh but some axes are unconstrained (see degenerate_axes)
  lost = 3,        ///< no fresh data (source stalled, tracking lost); the pose is stale
  fault = 4,       ///< the pipeline has failed (device error, estimator failure)
};

std::string_view to_string(PoseStatus status) noexcept;

/// A frame name in a fixed buffer ("base", "cam", "lidar", "target"); longer names truncate.
class FrameName {
 public:
  static constexpr std::size_t kCapacity = 31;
  FrameName() noexcept = default;
  FrameName(std::string_view name) noexcept;  // NOLINT: implicit, as a string is
  FrameName(const char* name) noexcept : FrameName(std::string_view(name)) {}  // NOLINT
  std::string_view view() const noexcept;
  bool operator==(const FrameName& other) const noexcept { return view() == other.view(); }

 private:
  std::array<char, kCapacity + 1> chars_{};
};

/// The pose of `child` in `parent`: p_parent = T_parent_child * p_child.
struct PoseMsg {
  FrameName parent = "world";
  FrameName child = "body";
  Eigen::Isometry3d T_parent_child = Eigen::Isometry3d::Identity();
  /// Covariance of [tx ty tz rx ry rz] (m, rad; rotation as a right perturbation);
  /// all NaN when the estimator gives none.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Constant(std::numeric_limits<double>::quiet_NaN());
  float quality = 0;                    ///< 0 (useless) .. 1 (best), estimator-defined
  PoseStatus status = PoseStatus::lost;
  std::uint8_t degenerate_axes = 0;     ///< bit i set: axis i of [tx ty tz rx ry rz] unconstrained
  std::uint64_t sequence = 0;           ///< increments per published message
  std::int64_t t_capture_ns = 0;        ///< capture time of the input that produced it
  std::int64_t latency_ns = 0;          ///< publish time minus capture time (host clock)

  bool has_covariance() const noexcept { return !std::isnan(covariance(0, 0)); }
  /// True when a consumer may act on the pose (status ok or degenerate).
  bool usable() const noexcept { return status == PoseStatus::ok || status == PoseStatus::degenerate; }
};

}  // namespace edgepose::core
