// SPDX-License-Identifier: Apache-2.0
/// ScanNormals: a surface normal at every point of one sweep, fitted to the sweep's own points
/// around that point (not around a voxel's centroid), with a range-dependent radius so that the
/// neighbourhood spans several lidar rings. Fixed memory.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "edgepose/est/registration/voxel_hash_index.hpp"

namespace edgepose::est {

/// The normal of a neighbourhood with covariance `cov` if it is a plane spread in two
/// directions (Pauly et al. 2002 surface variation): thin across, wide along both in-plane axes
/// (the second eigenvalue at least `min_spread_ratio` of the largest).
inline constexpr double kSweepMinSpreadRatio = 0.05;
bool plane_normal(const Eigen::Matrix3d& cov, Eigen::Vector3d& normal,
                  double min_spread_ratio = kSweepMinSpreadRatio) noexcept;

class ScanNormals {
 public:
  struct Config {
    /// Neighbourhood radius = clamp(radius_per_range * range, min_radius_m, max_radius_m). A
    /// VLP-16's rings are 2 deg apart: 0.09 rad of range reaches about two rings each side.
    double radius_per_range = 0.09;
    double min_radius_m = 0.2;
    double max_radius_m = 0.8;
    int min_points = 6;
    /// Normals seen at grazing incidence, |cos| between ray and normal below this, are dropped:
    /// far floor and roof between steel sets give a sawtooth whose sampling moves with the
    /// sensor's pitch and biases pitch and height (docs/lidar-odometry.md).
    double min_incidence_cos = 0.25;
  };
  /// Room for `max_points` points. Allocates once.
  ScanNormals(const Config& config, std::size_t max_points);

  /// normals[i] is the unit normal at points[i] (in the points' frame, the sensor at the
  /// origin), or zero where the neighbourhood is not a plane spread in two directions or is seen
  /// at grazing incidence: a lone
  /// ring is a curve whose best-fit "normal" tilts with the sensor (see docs/lidar-odometry.md).
  /// `normals` must have capacity for points.size(); it is overwritten. Never allocates.
  void compute(std::span<const Eigen::Vector3d> points, std::vector<Eigen::Vector3f>& normals) noexcept;

  /// The same one point at a time, for callers that need few of them: index() sorts `points`
  /// into cells (the span must stay valid and unchanged until the next index()), normal_at(i)
  /// is then compute()'s normals[i].
  void index(std::span<const Eigen::Vector3d> points) noexcept;
  Eigen::Vector3f normal_at(std::size_t i) const noexcept;

 private:
  Config config_;
  std::span<const Eigen::Vector3d> points_;  // of the last index()
  double cell_m_;
  VoxelHashIndex index_;
  std::vector<std::int32_t> cell_of_point_;
  std::vector<std::int32_t> cell_start_;   // counting sort: the points of cell c are
  std::vector<std::int32_t> cell_fill_;    // sorted_*_[cell_start_[c] .. + count)
  // The points in cell order, one array per coordinate: a neighbourhood is read in runs.
  std::vector<float> sorted_x_;
  std::vector<float> sorted_y_;
  std::vector<float> sorted_z_;
  std::vector<VoxelKey> cell_key_;
};

}  // namespace edgepose::est
