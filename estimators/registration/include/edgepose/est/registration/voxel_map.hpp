// SPDX-License-Identifier: Apache-2.0
/// VoxelMap: the local map of registration targets: a voxel hash holding a bounded number of
/// points per voxel (KISS-ICP, Vizzo et al. 2023, Sec. III-C), each with the surface normal its
/// sweep gave it (ScanNormals), and each voxel's plane and distribution computed on demand for
/// NDT. Fixed memory.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "edgepose/est/registration/voxel_hash_index.hpp"

namespace edgepose::est {

class VoxelMap {
 public:
  struct Config {
    double voxel_m = 0.5;             ///< map cell size
    int max_points_per_voxel = 20;    ///< later points in a full voxel are ignored
    double max_distance_m = 60.0;     ///< voxels farther than this from the sensor are evicted
    double normal_radius_m = 0.0;     ///< neighbourhood of a voxel's plane fit; 0: one voxel size
    /// A point closer than this to one its voxel holds adds nothing (the same place seen again
    /// by the next sweep) and is not stored, unless it replaces a far-measured one; 0: off.
    double min_spacing_m = 0.0;
  };
  /// Room for `max_voxels` voxels. Allocates once.
  VoxelMap(const Config& config, std::size_t max_voxels);

  void clear() noexcept;
  /// Adds world-frame points, with their world-frame normals (zero: none) and the range each
  /// was measured at, when those spans are not empty (then one per point). A full voxel trades
  /// its farthest-measured point for a new one measured at under half that range: a place
  /// first seen 30 m ahead is mapped again, better, when the sensor gets there (small pose
  /// errors grow with range). Returns how many points were dropped because the map was full.
  std::size_t add(std::span<const Eigen::Vector3d> points, std::span<const Eigen::Vector3f> normals = {},
                  std::span<const float> ranges = {}) noexcept;
  /// Whether add() would store a point at `q` measured at `range` now (later points of the
  /// same add() may fill its voxel first): lets a caller skip work on points the map ignores.
  bool accepts(const Eigen::Vector3d& q, float range) const noexcept;
  /// Prefetches the index entry of q's voxel, ahead of a lookup there (accepts(), nearest()).
  void prefetch(const Eigen::Vector3d& q) const noexcept { index_.prefetch(voxel_of(q, inv_voxel_)); }
  /// Forgets voxels whose centre is farther than max_distance_m from `center` (rebuilds the
  /// index in place).
  void evict_far_from(const Eigen::Vector3d& center) noexcept;

  /// The closest map point to `q` within `max_distance_m`, searched in the 3x3x3 voxels
  /// around q, skipping voxels whose box is already farther than the best so far.
  struct Neighbour {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< the point's own normal; zero: none
    std::int32_t voxel = -1;
    double distance_sq = 0;
    /// No other point of the 3x3x3 voxels searched is nearer to q than sqrt(this), found or
    /// not: the certificate NearestCache reuses a search by.
    double others_beyond_sq = 0;
  };
  bool nearest(const Eigen::Vector3d& q, double max_distance_m, Neighbour& out) const noexcept;

  /// The plane through the map points within `radius_m` (at most one voxel size) of q, when
  /// they form one (plane_normal, with a second spread of at least 0.2 of the first: stacked
  /// rings are a ribbon, not a plane). Earlier sweeps' rings cross a surface one sweep sees
  /// as a single ring (a floor at grazing incidence).
  bool fit_normal(const Eigen::Vector3d& q, double radius_m, Eigen::Vector3d& normal) const noexcept;

  /// Plane and distribution around a voxel: of the points in it and its 26 neighbours within
  /// normal_radius_m (at most one voxel size) of its centroid. One voxel alone often holds a single lidar ring, a line
  /// that has no normal. Cached until the map next changes.
  struct Shape {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< eigenvector of the smallest eigenvalue
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  ///< regularised inverse covariance (NDT)
    bool planar = false;   ///< enough points, a clear smallest eigenvalue and spread along two axes (fit_normal's test)
    bool valid = false;    ///< at least 5 points
  };
  const Shape& shape(std::int32_t voxel) const noexcept;
  /// The voxel containing q, or -1.
  std::int32_t voxel_at(const Eigen::Vector3d& q) const noexcept;

  std::size_t voxel_count() const noexcept { return records_used_; }
  std::size_t point_count() const noexcept;
  std::size_t capacity() const noexcept { return max_voxels_; }
  /// Changes with every change of the map, and no two maps in the process ever share one:
  /// equal versions mean the same points (NearestCache keeps its searches by it).
  std::uint64_t version() const noexcept { return version_; }
  const Config& config() const noexcept { return config_; }

 private:
  struct Record {
    VoxelKey key;
    int count = 0;
    int farthest = 0;  ///< index of the point measured at the longest range
  };
  /// Indexes the records afresh, with room for twice the voxels held (at least 1024, at most
  /// the capacity). The index probes only a table sized for that room, not for max_voxels: a
  /// map of 7k voxels in a 30k-voxel capacity then hashes into 512 kB, not 1 MB. Called again
  /// when the room is filled, it doubles it.
  void rebuild_index() noexcept;
  void changed() noexcept;  ///< takes a new version_
  /// Moves voxel record `from` and its points into record `to`.
  void move_record(std::size_t from, std::size_t to) noexcept;
  /// Fills `out` with point i of voxel record `slot` (kNone: nothing found, false) and the
  /// bound on every other point.
  bool finish(std::int32_t slot, int i, double distance_sq, double others_beyond_sq, Neighbour& out) const noexcept;
  /// Where a point measured at `range` goes in voxel record `r`: a free slot, the farthest
  /// point's slot when this one was measured at under half its range, or -1 (ignored; also
  /// for a free slot when q is within min_spacing_m of a point the voxel holds).
  int slot_for(const Record& r, std::size_t base, const Eigen::Vector3d& q, float range) const noexcept;
  /// Sums about `origin` of the points within radius_m of it, in the 3x3x3 voxels around `key`.
  struct Moments {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
    int n = 0;
    Eigen::Matrix3d covariance() const noexcept;  ///< needs n >= 2
  };
  Moments moments_around(const VoxelKey& key, const Eigen::Vector3d& origin, double radius_m) const noexcept;
  /// A stored point with its normal, in float: 24 bytes, so a search that finds the point
  /// has its normal in the same or the next cache line (1 mm resolution to 8 km from the
  /// map's origin; distances are taken in double from these values).
  struct Surfel {
    Eigen::Vector3f point;
    Eigen::Vector3f normal;  ///< zero: none
  };
  const Surfel* surfels_of(std::size_t record) const noexcept {
    return &surfels_[record * static_cast<std::size_t>(config_.max_points_per_voxel)];
  }

  Config config_;
  double inv_voxel_;
  std::size_t max_voxels_;
  VoxelHashIndex index_;
  std::vector<Record> records_;
  std::vector<Surfel> surfels_;  // max_voxels * max_points_per_voxel
  std::vector<float> ranges_;     // one per surfel
  mutable std::vector<Shape> shapes_;
  mutable std::vector<std::uint64_t> shape_version_;  // map version each shape was computed at
  std::uint64_t version_ = 0;                          // set by the constructor and every change
  std::size_t records_used_ = 0;
};

}  // namespace edgepose::est
