// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/scan_normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace edgepose::est {

namespace {
// Pauly et al. 2002 surface variation: thin across the surface, spread along it in two
// directions (the same tests VoxelMap applies to its voxels' planes).
constexpr double kPlanarRatio = 0.1;
constexpr double kMinSpreadRatio = 0.05;
// Cells are half the largest radius wide: two cells each way cover any neighbourhood.
constexpr int kMaxReach = 2;
}  // namespace

bool plane_normal(const Eigen::Matrix3d& cov, Eigen::Vector3d& normal) noexcept {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
  normal = eig.eigenvectors().col(0);
  return ev(0) < kPlanarRatio * ev(1) && ev(1) > kMinSpreadRatio * ev(2);
}

ScanNormals::ScanNormals(const Config& config, std::size_t max_points)
    : config_(config),
      cell_m_(config.max_radius_m / 2.0),  // a +-2 cell search covers the largest radius
      index_(max_points),
      cell_of_point_(max_points),
      cell_start_(max_points + 1),
      cell_fill_(max_points),
      order_(max_points),
      cell_key_(max_points) {}

void ScanNormals::compute(std::span<const Eigen::Vector3d> points, std::vector<Eigen::Vector3f>& normals) noexcept {
  index(points);
  normals.clear();
  normals.resize(points.size(), Eigen::Vector3f::Zero());  // within capacity: no allocation
  for (std::size_t i = 0; i < points_.size(); ++i) normals[i] = normal_at(i);
}

void ScanNormals::index(std::span<const Eigen::Vector3d> points) noexcept {
  points_ = points.first(std::min(points.size(), order_.size()));  // beyond capacity: no normal
  index_.clear();
  const double inv = 1.0 / cell_m_;
  std::size_t cells = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const VoxelKey k = voxel_of(points_[i], inv);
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
    order_[static_cast<std::size_t>(cell_start_[c] + cell_fill_[c]++)] = static_cast<std::int32_t>(i);
  }
}

Eigen::Vector3f ScanNormals::normal_at(std::size_t i) const noexcept {
  if (i >= points_.size()) return Eigen::Vector3f::Zero();
  const double inv = 1.0 / cell_m_;
  const Eigen::Vector3d& p = points_[i];
  const double radius = std::clamp(config_.radius_per_range * p.norm(), config_.min_radius_m, config_.max_radius_m);
  const double radius_sq = radius * radius;
  const int reach = std::min(static_cast<int>(std::ceil(radius * inv - 1e-9)), kMaxReach);
  const VoxelKey home = cell_key_[static_cast<std::size_t>(cell_of_point_[i])];
  // Per axis, the cell offsets whose slab comes within the radius (gap^2 to it), so the cells
  // a sphere cannot touch cost no hash lookup.
  const Eigen::Vector3d local = p * inv - home.cast<double>();  // inside the home cell, [0, 1)^3
  double gap[3][2 * kMaxReach + 1];
  int offsets[3][2 * kMaxReach + 1];
  int n_offsets[3];
  for (int a = 0; a < 3; ++a) {
    n_offsets[a] = 0;
    for (int d = -reach; d <= reach; ++d) {
      const double g = d < 0 ? (local(a) - d - 1) * cell_m_ : d > 0 ? (d - local(a)) * cell_m_ : 0.0;
      if (g * g > radius_sq) continue;
      gap[a][n_offsets[a]] = g * g;
      offsets[a][n_offsets[a]++] = d;
    }
  }
  // Moments about p itself: the fitted plane passes near the point it is used for.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  int count = 0;
  for (int x = 0; x < n_offsets[0]; ++x) {
    for (int y = 0; y < n_offsets[1]; ++y) {
      for (int z = 0; z < n_offsets[2]; ++z) {
        if (gap[0][x] + gap[1][y] + gap[2][z] > radius_sq) continue;
        const std::int32_t c = index_.find(home + VoxelKey(offsets[0][x], offsets[1][y], offsets[2][z]));
        if (c == VoxelHashIndex::kNone) continue;
        const auto cu = static_cast<std::size_t>(c);
        for (std::int32_t k = cell_start_[cu]; k < cell_start_[cu + 1]; ++k) {
          const Eigen::Vector3d d = points_[static_cast<std::size_t>(order_[static_cast<std::size_t>(k)])] - p;
          if (d.squaredNorm() > radius_sq) continue;
          sum += d;
          sum_sq.noalias() += d * d.transpose();
          ++count;
        }
      }
    }
  }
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
