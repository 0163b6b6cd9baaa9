// SPDX-License-Identifier: Apache-2.0
/// AdaptiveThreshold: the correspondence distance from how far the motion model was off
/// recently (KISS-ICP, Vizzo et al. 2023, Sec. III-D, Eq. 4-5).
#pragma once

#include <Eigen/Geometry>

namespace edgepose::est {

class AdaptiveThreshold {
 public:
  struct Config {
    double initial_threshold_m = 2.0;  ///< before any motion has been seen
    double min_motion_m = 0.1;         ///< corrections smaller than this do not update sigma
    double max_range_m = 100.0;        ///< turns a rotation error into a distance at the far end
    /// Upper bound: a rotation misprediction seen at max range must not open the window so far
    /// that wrong surfaces match (in a 5 m roadway, nothing 1 m away is the same surface), which
    /// would feed back into a larger misprediction.
    double max_threshold_m = 1.0;
  };
  explicit AdaptiveThreshold(const Config& config) : config_(config) {}

  /// Records how far the prediction was from the registered pose (T_pred^-1 * T_reg).
  void update(const Eigen::Isometry3d& model_deviation) noexcept;
  /// 3 sigma of the recorded deviations, or the initial threshold.
  double threshold_m() const noexcept;
  void reset() noexcept { sum_sq_ = 0, count_ = 0; }

 private:
  Config config_;
  double sum_sq_ = 0;
  int count_ = 0;
};

}  // namespace edgepose::est
