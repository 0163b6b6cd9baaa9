// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/voxel_grid.hpp"

namespace edgepose::est {

VoxelGrid::VoxelGrid(std::size_t max_points) : index_(max_points), counts_(max_points, 0), max_points_(max_points) {
  selected_.reserve(max_points);
}

VoxelGrid::Counts VoxelGrid::select(std::span<const Eigen::Vector3d> in, double voxel_m,
                                    std::vector<std::int32_t>& kept) noexcept {
  Counts counts;
  kept.clear();
  index_.clear(in.size());  // at most one voxel per point
  const double inv = 1.0 / voxel_m;
  PrefetchedVoxels voxels(in, inv, index_);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const VoxelKey key = voxels.next(i);
    // One probe: insert() refuses a key it holds. Once full, a known key is no drop.
    const bool room = kept.size() < kept.capacity() && index_.size() < index_.limit();
    if (room ? !index_.insert(key, static_cast<std::int32_t>(kept.size())) : index_.find(key) != VoxelHashIndex::kNone) continue;
    if (!room) {
      ++counts.dropped;
      continue;
    }
    kept.push_back(static_cast<std::int32_t>(i));  // within the reserved capacity: no allocation
  }
  counts.kept = kept.size();
  return counts;
}

VoxelGrid::Counts VoxelGrid::downsample(std::span<const Eigen::Vector3d> in, double voxel_m,
                                        std::vector<Eigen::Vector3d>& out) noexcept {
  Counts counts = select(in, voxel_m, selected_);
  out.clear();
  for (const std::int32_t i : selected_) {
    if (out.size() == out.capacity()) continue;  // counted below
    out.push_back(in[static_cast<std::size_t>(i)]);
  }
  counts.dropped += selected_.size() - out.size();
  counts.kept = out.size();
  return counts;
}

std::size_t VoxelGrid::keep_connected(std::span<const Eigen::Vector3d> points, double radius_m, int min_neighbours,
                                      std::vector<std::int32_t>& kept) noexcept {
  index_.clear(points.size());
  const double inv = 1.0 / radius_m;
  std::size_t voxels = 0;
  for (const Eigen::Vector3d& p : points) {
    const VoxelKey k = voxel_of(p, inv);
    const std::int32_t slot = index_.find(k);
    if (slot != VoxelHashIndex::kNone) {
      ++counts_[static_cast<std::size_t>(slot)];
    } else if (voxels < max_points_ && index_.insert(k, static_cast<std::int32_t>(voxels))) {
      counts_[voxels++] = 1;
    }
  }
  kept.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const VoxelKey k = voxel_of(points[i], inv);
    int n = -1;  // the point itself is not its own neighbour
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::int32_t slot = index_.find(k + VoxelKey(dx, dy, dz));
          if (slot != VoxelHashIndex::kNone) n += counts_[static_cast<std::size_t>(slot)];
        }
      }
    }
    if (n >= min_neighbours && kept.size() < kept.capacity()) kept.push_back(static_cast<std::int32_t>(i));
  }
  return points.size() - kept.size();
}

}  // namespace edgepose::est
