// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/scan_normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "edgepose/est/registration/neighbour_cells.hpp"

namespace edgepose::est {

namespace {
// Pauly et al. 2002 surface variation: thin across the surface, spread along it in two
// directions (VoxelMap applies the same tests to its planes, with a stricter spread).
constexpr double kPlanarRatio = 0.1;
}  // namespace

bool plane_normal(const Eigen::Matrix3d& cov, Eigen::Vector3d& normal, double min_spread_ratio) noexcept {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
  normal = eig.eigenvectors().col(0);
  return ev(0) < kPlanarRatio * ev(1) && ev(1) > min_spread_ratio * ev(2);
}

ScanNormals::ScanNormals(const Config& config, std::size_t max_points)
    : config_(config),
      cell_m_(config.max_radius_m),  // a +-1 cell search covers the largest radius: at most 27 lookups
      index_(max_points),
      cell_of_point_(max_points),
      cell_start_(max_points + 1),
      cell_fill_(max_points),
      sorted_x_(max_points + 3),  // a four-lane load from the last point stays inside
      sorted_y_(max_points + 3),
      sorted_z_(max_points + 3),
      cell_key_(max_points) {}

void ScanNormals::compute(std::span<const Eigen::Vector3d> points, std::vector<Eigen::Vector3f>& normals) noexcept {
  index(points);
  normals.clear();
  normals.resize(points.size(), Eigen::Vector3f::Zero());  // within capacity: no allocation
  for (std::size_t i = 0; i < points_.size(); ++i) normals[i] = normal_at(i);
}

void ScanNormals::index(std::span<const Eigen::Vector3d> points) noexcept {
  points_ = points.first(std::min(points.size(), cell_of_point_.size()));  // beyond capacity: no normal
  index_.clear(points_.size());  // at most one cell per point
  const double inv = 1.0 / cell_m_;
  std::size_t cells = 0;
  PrefetchedVoxels voxels(points_, inv, index_);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const VoxelKey k = voxels.next(i);
    std::int32_t c = index_.find(k);
    if (c == VoxelHashIndex::kNone) {
      c = static_cast<std::int32_t>(cells);
      index_.insert(k, c);
      cell_key_[cells] = k;
      cell_fill_[cells++] = 0;
    }
    cell_of_point_[i] = c;
    ++cell_fill_[static_cast<std::size_t>(c)];
  }
  cell_start_[0] = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    cell_start_[c + 1] = cell_start_[c] + cell_fill_[c];
    cell_fill_[c] = 0;
  }
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const auto c = static_cast<std::size_t>(cell_of_point_[i]);
    const auto k = static_cast<std::size_t>(cell_start_[c] + cell_fill_[c]++);
    sorted_x_[k] = static_cast<float>(points_[i].x());
    sorted_y_[k] = static_cast<float>(points_[i].y());
    sorted_z_[k] = static_cast<float>(points_[i].z());
  }
}

Eigen::Vector3f ScanNormals::normal_at(std::size_t i) const noexcept {
  if (i >= points_.size()) return Eigen::Vector3f::Zero();
  const double inv = 1.0 / cell_m_;
  const Eigen::Vector3d& p = points_[i];
  const double radius = std::clamp(config_.radius_per_range * p.norm(), config_.min_radius_m, config_.max_radius_m);
  const double radius_sq = radius * radius;
  const int reach = std::min(static_cast<int>(std::ceil(radius * inv - 1e-9)), NeighbourCells::kMaxReach);
  const VoxelKey home = cell_key_[static_cast<std::size_t>(cell_of_point_[i])];
  // Moments about p itself: the fitted plane passes near the point it is used for. The six
  // distinct second moments are summed as scalars (the matrix is symmetric), four points at a
  // time in float lanes (SSE2 / NEON); lanes past a cell's end are masked out.
  using Lanes = Eigen::Array4f;
  using Load = Eigen::Map<const Lanes, Eigen::Unaligned>;
  const Lanes lane(0, 1, 2, 3);
  const Eigen::Vector3f pf = p.cast<float>();
  const auto radius_sq_f = static_cast<float>(radius_sq);
  Lanes sx = Lanes::Zero(), sy = sx, sz = sx, xx = sx, xy = sx, xz = sx, yy = sx, yz = sx, zz = sx, n = sx;
  const NeighbourCells cells(p * inv - home.cast<double>(), cell_m_, reach, radius_sq);
  cells.for_each(radius_sq, [&](const VoxelKey& offset) {
    const std::int32_t c = index_.find(home + offset);
    if (c == VoxelHashIndex::kNone) return;
    const auto cu = static_cast<std::size_t>(c);
    const auto end = static_cast<std::size_t>(cell_start_[cu + 1]);
    for (auto k = static_cast<std::size_t>(cell_start_[cu]); k < end; k += 4) {
      const Lanes dx = Load(&sorted_x_[k]) - pf.x(), dy = Load(&sorted_y_[k]) - pf.y(), dz = Load(&sorted_z_[k]) - pf.z();
      const Lanes in = (dx * dx + dy * dy + dz * dz <= radius_sq_f && lane < static_cast<float>(end - k))
                           .select(Lanes::Ones(), Lanes::Zero());
      const Lanes wx = in * dx, wy = in * dy, wz = in * dz;
      sx += wx, sy += wy, sz += wz;
      xx += wx * dx, xy += wx * dy, xz += wx * dz, yy += wy * dy, yz += wy * dz, zz += wz * dz;
      n += in;
    }
  });
  const double count = n.sum();
  const Eigen::Vector3d sum(sx.sum(), sy.sum(), sz.sum());
  Eigen::Matrix3d sum_sq;
  sum_sq << xx.sum(), xy.sum(), xz.sum(), xy.sum(), yy.sum(), yz.sum(), xz.sum(), yz.sum(), zz.sum();
  if (count < config_.min_points) return Eigen::Vector3f::Zero();
  const Eigen::Vector3d mean = sum / count;
  Eigen::Vector3d normal;
  if (plane_normal((sum_sq - count * mean * mean.transpose()) / (count - 1), normal) &&
      std::abs(normal.dot(p)) >= config_.min_incidence_cos * p.norm()) {
    return normal.cast<float>();
  }
  return Eigen::Vector3f::Zero();
}

}  // namespace edgepose::est
