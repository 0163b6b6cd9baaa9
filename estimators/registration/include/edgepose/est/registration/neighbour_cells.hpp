// SPDX-License-Identifier: Apache-2.0
/// NeighbourCells: the grid cells around a point that a ball can reach, found per axis first
/// (the slabs within reach), so cells the ball cannot touch cost no hash lookup. Shared by the
/// map's nearest-neighbour and moment queries and by ScanNormals.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>

#include "edgepose/est/registration/voxel_hash_index.hpp"

namespace edgepose::est {

class NeighbourCells {
 public:
  static constexpr int kMaxReach = 2;

  /// `local`: the point's position inside its cell in cell units, [0, 1)^3; cells of `cell_m`;
  /// offsets up to `reach` (<= kMaxReach) each way; only slabs nearer than sqrt(bound_sq) kept.
  NeighbourCells(const Eigen::Vector3d& local, double cell_m, int reach, double bound_sq) noexcept {
    for (int a = 0; a < 3; ++a) {
      count_[a] = 0;
      for (int d = -reach; d <= reach; ++d) {
        const double g = d < 0 ? (local(a) - d - 1) * cell_m : d > 0 ? (d - local(a)) * cell_m : 0.0;
        if (g * g >= bound_sq && d != 0) {
          dropped_gap_sq_ = std::min(dropped_gap_sq_, g * g);  // every cell of this slab is at least this far
          continue;
        }
        gap_sq_[a][count_[a]] = g * g;
        offset_[a][count_[a]++] = d;
      }
    }
  }

  /// Calls visit(offset) for every cell whose box is nearer than sqrt(bound_sq), the home cell
  /// (offset zero) included. `bound_sq` is read before each cell, so a search may shrink it.
  /// Returns the squared distance to the nearest box within reach that was not visited
  /// (infinity when all were): nothing skipped is nearer.
  template <class Visit>
  double for_each(const double& bound_sq, Visit&& visit) const {
    double skipped_sq = dropped_gap_sq_;
    for (int x = 0; x < count_[0]; ++x) {
      for (int y = 0; y < count_[1]; ++y) {
        for (int z = 0; z < count_[2]; ++z) {
          const double gap_sq = gap_sq_[0][x] + gap_sq_[1][y] + gap_sq_[2][z];
          if (gap_sq >= bound_sq) {
            skipped_sq = std::min(skipped_sq, gap_sq);
            continue;
          }
          visit(VoxelKey(offset_[0][x], offset_[1][y], offset_[2][z]));
        }
      }
    }
    return skipped_sq;
  }

 private:
  double gap_sq_[3][2 * kMaxReach + 1];
  int offset_[3][2 * kMaxReach + 1];
  int count_[3];
  double dropped_gap_sq_ = std::numeric_limits<double>::infinity();  // nearest slab left out
};

}  // namespace edgepose::est
