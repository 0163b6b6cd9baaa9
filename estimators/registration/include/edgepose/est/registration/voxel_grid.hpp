// SPDX-License-Identifier: Apache-2.0
/// VoxelGrid: fixed-memory voxel downsampling and radius outlier removal of a point set.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "edgepose/est/registration/voxel_hash_index.hpp"

namespace edgepose::est {

class VoxelGrid {
 public:
  /// Room for `max_points` input points (and as many voxels). Allocates once.
  explicit VoxelGrid(std::size_t max_points);

  /// Keeps the first point that falls in each voxel of `voxel_m`: an actual measurement, not
  /// an average that blurs edges (as KISS-ICP, Vizzo et al. 2023, Sec. III-B). `out` must have
  /// capacity for in.size() points; it is cleared first. Points past capacity are dropped and
  /// counted in the return value's second member.
  struct Counts {
    std::size_t kept = 0;
    std::size_t dropped = 0;
  };
  Counts downsample(std::span<const Eigen::Vector3d> in, double voxel_m, std::vector<Eigen::Vector3d>& out) noexcept;
  /// The same choice as indices into `in`, for data that travels with the points (normals).
  Counts select(std::span<const Eigen::Vector3d> in, double voxel_m, std::vector<std::int32_t>& kept) noexcept;

  /// Radius outlier removal on a grid: `kept` lists, in order, the points whose 3x3x3 block
  /// of `radius_m` voxels holds at least `min_neighbours` other points (lone returns from dust
  /// or the drone's own rotor arms). Returns how many were removed.
  std::size_t keep_connected(std::span<const Eigen::Vector3d> points, double radius_m, int min_neighbours,
                             std::vector<std::int32_t>& kept) noexcept;

 private:
  VoxelHashIndex index_;
  std::vector<std::int32_t> counts_;
  std::vector<std::int32_t> selected_;  // downsample's choice
  std::size_t max_points_;
};

}  // namespace edgepose::est
