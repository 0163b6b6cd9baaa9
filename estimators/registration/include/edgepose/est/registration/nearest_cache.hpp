// SPDX-License-Identifier: Apache-2.0
/// NearestCache: the map's nearest-neighbour searches of one registration, reused while they
/// provably still hold. Gauss-Newton moves the source points by less than a millimetre after
/// its first steps, so the search of the last iteration usually still answers: a point that
/// moved by m since its search, whose old neighbour is now at d, has the same nearest
/// neighbour when d < b - m, b the distance within which the search saw no other map point
/// (VoxelMap::Neighbour::others_beyond_sq; triangle inequality). The answers are those of a
/// fresh search. Fixed memory.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "edgepose/est/registration/voxel_map.hpp"

namespace edgepose::est {

class NearestCache {
 public:
  /// Room for `max_points` source points; more are searched every time.
  explicit NearestCache(std::size_t max_points);

  /// Call at the start of each registration. The searches are kept while the map (its
  /// version) and the correspondence distance stay the same: a second registration of the
  /// same sweep after a new deskew starts from them.
  void begin(const VoxelMap& map, double max_distance_m) noexcept;
  /// map.nearest(q, max_distance_m) for source point `i` now at `q`.
  bool nearest(std::size_t i, const Eigen::Vector3d& q, VoxelMap::Neighbour& out) noexcept;

  std::size_t searches() const noexcept { return searches_; }  ///< since begin()
  std::size_t reuses() const noexcept { return reuses_; }

 private:
  struct Entry {
    Eigen::Vector3d query = Eigen::Vector3d::Zero();  // where the point was when searched
    VoxelKey home = VoxelKey::Zero();                  // its voxel then: the 3x3x3 searched
    double others_beyond_m = 0;                        // sqrt of neighbour.others_beyond_sq, taken once
    std::uint32_t generation = 0;                      // valid when equal to generation_
    bool found = false;
    VoxelMap::Neighbour neighbour;
  };
  const VoxelMap* map_ = nullptr;
  std::uint64_t map_version_ = 0;
  double max_distance_m_ = 0;
  double inv_voxel_ = 1;
  std::uint32_t generation_ = 0;
  std::vector<Entry> entries_;
  std::size_t searches_ = 0;
  std::size_t reuses_ = 0;
};

}  // namespace edgepose::est
