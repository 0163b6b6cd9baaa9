// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/voxel_map.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "edgepose/est/registration/neighbour_cells.hpp"
#include "edgepose/est/registration/scan_normals.hpp"

namespace edgepose::est {

namespace {
constexpr int kMinShapePoints = 5;
// A plane in the map must spread along its second axis by at least this fraction of its first
// (eigenvalues), four times a sweep's own test (plane_normal): the map holds rings of many
// sweeps, and a held estimate stacks each sweep's floor ring onto the last one's, a ribbon a
// few centimetres high that the sweep's test takes for a wall across the roadway (tilted
// 40-50 deg towards the axis on box seed 17; docs/lidar-odometry.md, "The probe").
constexpr double kMapMinSpreadRatio = 0.2;
// The smallest room the index is sized for (it grows by doubling as voxels are added).
constexpr std::size_t kMinIndexRoom = 1024;
// NDT covariances are regularised so the smallest eigenvalue is at least this fraction of the
// largest (Magnusson 2009, Sec. 6.2), keeping a flat cell's information finite.
constexpr double kNdtMinEigenRatio = 0.01;
}  // namespace

VoxelMap::VoxelMap(const Config& config, std::size_t max_voxels)
    : config_(config),
      inv_voxel_(1.0 / config.voxel_m),
      max_voxels_(max_voxels),
      index_(max_voxels),
      records_(max_voxels),
      surfels_(max_voxels * static_cast<std::size_t>(config.max_points_per_voxel),
               Surfel{Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()}),
      ranges_(surfels_.size(), 0.0f),
      shapes_(max_voxels),
      shape_version_(max_voxels, 0) {
  rebuild_index();
  changed();
}

void VoxelMap::changed() noexcept {
  static std::atomic<std::uint64_t> last{0};  // process-wide: versions are never reused
  version_ = ++last;
}

void VoxelMap::clear() noexcept {
  records_used_ = 0;
  rebuild_index();
  changed();
}

std::size_t VoxelMap::add(std::span<const Eigen::Vector3d> points, std::span<const Eigen::Vector3f> normals,
                          std::span<const float> ranges) noexcept {
  std::size_t dropped = 0;
  const auto per_voxel = static_cast<std::size_t>(config_.max_points_per_voxel);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    const VoxelKey key = voxel_of(p, inv_voxel_);
    std::int32_t slot = index_.find(key);
    if (slot == VoxelHashIndex::kNone) {
      if (records_used_ == max_voxels_) {
        ++dropped;
        continue;
      }
      if (records_used_ == index_.limit()) rebuild_index();  // full: twice the room, within its table
      slot = static_cast<std::int32_t>(records_used_++);
      index_.insert(key, slot);
      records_[static_cast<std::size_t>(slot)] = {key, 0, 0};
    }
    Record& r = records_[static_cast<std::size_t>(slot)];
    const std::size_t base = static_cast<std::size_t>(slot) * per_voxel;
    const float range = ranges.empty() ? 0.0f : ranges[i];
    const int at = slot_for(r, base, p, range);
    if (at < 0) continue;
    if (at == r.count) ++r.count;
    surfels_[base + static_cast<std::size_t>(at)] = {p.cast<float>(), normals.empty() ? Eigen::Vector3f::Zero() : normals[i]};
    ranges_[base + static_cast<std::size_t>(at)] = range;
    if (at == r.farthest || range > ranges_[base + static_cast<std::size_t>(r.farthest)]) {
      r.farthest = static_cast<int>(std::max_element(&ranges_[base], &ranges_[base] + r.count) - &ranges_[base]);
    }
  }
  changed();
  return dropped;
}

int VoxelMap::slot_for(const Record& r, std::size_t base, const Eigen::Vector3d& q, float range) const noexcept {
  if (r.count < config_.max_points_per_voxel) {
    if (config_.min_spacing_m <= 0) return r.count;  // spacing off: no scan
    const double spacing_sq = config_.min_spacing_m * config_.min_spacing_m;
    for (int i = 0; i < r.count; ++i) {
      if ((surfels_[base + static_cast<std::size_t>(i)].point.cast<double>() - q).squaredNorm() < spacing_sq) return -1;
    }
    return r.count;
  }
  return range < 0.5f * ranges_[base + static_cast<std::size_t>(r.farthest)] ? r.farthest : -1;
}

bool VoxelMap::accepts(const Eigen::Vector3d& q, float range) const noexcept {
  const std::int32_t slot = index_.find(voxel_of(q, inv_voxel_));
  if (slot == VoxelHashIndex::kNone) return records_used_ < max_voxels_;
  const auto s = static_cast<std::size_t>(slot);
  return slot_for(records_[s], s * static_cast<std::size_t>(config_.max_points_per_voxel), q, range) >= 0;
}

void VoxelMap::evict_far_from(const Eigen::Vector3d& center) noexcept {
  const double max_sq = config_.max_distance_m * config_.max_distance_m;
  // Distance from the voxel's centre, which its key gives, so the test reads the records
  // alone (20 bytes each, in a row), not a point 600 bytes apart per voxel.
  const Eigen::Vector3d c = center * inv_voxel_ - Eigen::Vector3d::Constant(0.5);
  const double max_sq_cells = max_sq * inv_voxel_ * inv_voxel_;
  bool moved = false;
  for (std::size_t i = 0; i < records_used_;) {
    if ((records_[i].key.cast<double>() - c).squaredNorm() <= max_sq_cells) {
      ++i;
      continue;
    }
    // The last record fills the hole: the order of records means nothing, and the map moves
    // one voxel's points per eviction, not every voxel after it.
    const std::size_t last = --records_used_;
    if (i != last) move_record(last, i);
    moved = true;
  }
  if (moved) {
    rebuild_index();
    changed();
  }
}

void VoxelMap::move_record(std::size_t from, std::size_t to) noexcept {
  const auto per_voxel = static_cast<std::size_t>(config_.max_points_per_voxel);
  const Record& r = records_[from];
  std::copy_n(&surfels_[from * per_voxel], r.count, &surfels_[to * per_voxel]);
  std::copy_n(&ranges_[from * per_voxel], r.count, &ranges_[to * per_voxel]);
  records_[to] = r;
}

void VoxelMap::rebuild_index() noexcept {
  index_.clear(std::max(2 * records_used_, kMinIndexRoom));
  for (std::size_t i = 0; i < records_used_; ++i) index_.insert(records_[i].key, static_cast<std::int32_t>(i));
}

std::size_t VoxelMap::point_count() const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < records_used_; ++i) n += static_cast<std::size_t>(records_[i].count);
  return n;
}

std::int32_t VoxelMap::voxel_at(const Eigen::Vector3d& q) const noexcept { return index_.find(voxel_of(q, inv_voxel_)); }

bool VoxelMap::nearest(const Eigen::Vector3d& q, double max_distance_m, Neighbour& out) const noexcept {
  const VoxelKey center = voxel_of(q, inv_voxel_);
  double best = max_distance_m * max_distance_m;
  double second = std::numeric_limits<double>::infinity();  // every other point scanned
  std::int32_t best_slot = VoxelHashIndex::kNone;
  int best_i = 0;
  const auto scan = [&](std::int32_t slot) {
    const Record& r = records_[static_cast<std::size_t>(slot)];
    const Surfel* own = surfels_of(static_cast<std::size_t>(slot));
    for (int i = 0; i < r.count; ++i) {
      const double d = (own[i].point.cast<double>() - q).squaredNorm();
      if (d < best) {
        if (best_slot != VoxelHashIndex::kNone) second = best;
        best = d;
        best_slot = slot;
        best_i = i;
      } else if (d < second) {
        second = d;
      }
    }
  };
  // The home voxel first: its nearest point usually bounds the search so tightly that no
  // neighbour's box can beat it, which saves most of the 26 neighbour lookups.
  if (const std::int32_t home = index_.find(center); home != VoxelHashIndex::kNone) scan(home);
  // Then the neighbours whose box is nearer than the best so far: usually none, which the
  // distance to the home voxel's nearest face shows at once.
  const Eigen::Vector3d local = q * inv_voxel_ - center.cast<double>();
  const double face = config_.voxel_m * std::min(local.minCoeff(), 1.0 - local.maxCoeff());
  if (best_slot != VoxelHashIndex::kNone && face * face >= best) {
    return finish(best_slot, best_i, best, std::min(second, face * face), out);
  }
  const NeighbourCells cells(local, config_.voxel_m, 1, best);
  const double skipped_sq = cells.for_each(best, [&](const VoxelKey& offset) {
    if (offset.isZero()) return;
    if (const std::int32_t slot = index_.find(center + offset); slot != VoxelHashIndex::kNone) scan(slot);
  });
  return finish(best_slot, best_i, best, std::min(second, skipped_sq), out);
}

bool VoxelMap::finish(std::int32_t slot, int i, double distance_sq, double others_beyond_sq, Neighbour& out) const noexcept {
  out.others_beyond_sq = others_beyond_sq;
  if (slot == VoxelHashIndex::kNone) return false;
  const std::size_t at = static_cast<std::size_t>(slot) * static_cast<std::size_t>(config_.max_points_per_voxel) +
                         static_cast<std::size_t>(i);
  out.point = surfels_[at].point.cast<double>();
  out.normal = surfels_[at].normal.cast<double>();
  out.voxel = slot;
  out.distance_sq = distance_sq;
  return true;
}

VoxelMap::Moments VoxelMap::moments_around(const VoxelKey& key, const Eigen::Vector3d& origin,
                                           double radius_m) const noexcept {
  Moments m;
  const double radius_sq = radius_m * radius_m;
  const NeighbourCells cells(origin * inv_voxel_ - key.cast<double>(), config_.voxel_m, 1, radius_sq);
  cells.for_each(radius_sq, [&](const VoxelKey& offset) {
    const std::int32_t slot = index_.find(key + offset);
    if (slot == VoxelHashIndex::kNone) return;
    const Record& r = records_[static_cast<std::size_t>(slot)];
    const Surfel* own = surfels_of(static_cast<std::size_t>(slot));
    for (int i = 0; i < r.count; ++i) {
      const Eigen::Vector3d d = own[i].point.cast<double>() - origin;
      if (d.squaredNorm() > radius_sq) continue;
      m.sum += d;
      m.sum_sq.noalias() += d * d.transpose();
      ++m.n;
    }
  });
  return m;
}

Eigen::Matrix3d VoxelMap::Moments::covariance() const noexcept {
  const Eigen::Vector3d mean = sum / n;
  return (sum_sq - n * mean * mean.transpose()) / (n - 1);
}

bool VoxelMap::fit_normal(const Eigen::Vector3d& q, double radius_m, Eigen::Vector3d& normal) const noexcept {
  const Moments m = moments_around(voxel_of(q, inv_voxel_), q, radius_m);
  return m.n >= kMinShapePoints && plane_normal(m.covariance(), normal, kMapMinSpreadRatio);
}

const VoxelMap::Shape& VoxelMap::shape(std::int32_t voxel) const noexcept {
  const auto v = static_cast<std::size_t>(voxel);
  Shape& s = shapes_[v];
  if (shape_version_[v] == version_) return s;
  shape_version_[v] = version_;
  s = Shape{};
  const Record& r = records_[v];
  if (r.count == 0) return s;
  const Surfel* own = surfels_of(v);
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (int i = 0; i < r.count; ++i) center += own[i].point.cast<double>();
  center /= r.count;
  // Moments of the neighbourhood's points within one voxel size of the centroid.
  const double radius = config_.normal_radius_m > 0 ? std::min(config_.normal_radius_m, config_.voxel_m) : config_.voxel_m;
  const Moments m = moments_around(r.key, center, radius);
  if (m.n < kMinShapePoints) return s;
  const Eigen::Vector3d mean_d = m.sum / m.n;
  const Eigen::Matrix3d cov = m.covariance();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
  s.mean = center + mean_d;
  s.planar = plane_normal(cov, s.normal, kMapMinSpreadRatio);
  const double floor = std::max(ev(2) * kNdtMinEigenRatio, 1e-6);
  s.information = eig.eigenvectors() * ev.cwiseMax(floor).cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  s.valid = true;
  return s;
}

}  // namespace edgepose::est
