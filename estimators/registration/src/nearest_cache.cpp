// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/nearest_cache.hpp"

#include <cmath>

namespace edgepose::est {

namespace {
// Margin for the rounding of the distances compared (m): a near tie is searched again.
constexpr double kSlackM = 1e-9;
}  // namespace

NearestCache::NearestCache(std::size_t max_points) : entries_(max_points) {}

void NearestCache::begin(const VoxelMap& map, double max_distance_m) noexcept {
  searches_ = 0;
  reuses_ = 0;
  if (map_ == &map && map_version_ == map.version() && max_distance_m_ == max_distance_m) return;
  map_ = &map;
  map_version_ = map.version();
  max_distance_m_ = max_distance_m;
  inv_voxel_ = 1.0 / map.config().voxel_m;
  if (++generation_ == 0) {  // wrapped: no entry may look valid
    for (Entry& e : entries_) e.generation = 0;
    generation_ = 1;
  }
}

bool NearestCache::nearest(std::size_t i, const Eigen::Vector3d& q, VoxelMap::Neighbour& out) noexcept {
  if (i >= entries_.size()) return map_->nearest(q, max_distance_m_, out);
  Entry& e = entries_[i];
  const VoxelKey home = voxel_of(q, inv_voxel_);
  if (e.generation == generation_ && e.home == home) {
    // No map point other than the one found is nearer to q than this.
    const double others_m = e.others_beyond_m - (q - e.query).norm() - kSlackM;
    if (e.found) {
      const double d_sq = (q - e.neighbour.point).squaredNorm();
      if (others_m > 0 && d_sq < others_m * others_m && d_sq < max_distance_m_ * max_distance_m_) {
        out = e.neighbour;
        out.distance_sq = d_sq;
        ++reuses_;
        return true;
      }
    } else if (others_m >= max_distance_m_) {
      ++reuses_;
      return false;
    }
  }
  ++searches_;
  e.generation = generation_;
  e.home = home;
  e.query = q;
  e.found = map_->nearest(q, max_distance_m_, e.neighbour);
  e.others_beyond_m = std::sqrt(e.neighbour.others_beyond_sq);
  out = e.neighbour;
  return e.found;
}

}  // namespace edgepose::est
