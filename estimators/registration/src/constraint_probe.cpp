// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/constraint_probe.hpp"

#include <algorithm>
#include <cmath>

namespace edgepose::est {

namespace {

// A plane whose normal is within 60 deg of the direction lies across it.
constexpr double kAcrossCos = 0.5;

// Second difference of the mean squared residual along unit u at one step, halved, over step^2.
double curvature_along(std::span<const Eigen::Vector3d> source, const VoxelMap& map, const Eigen::Isometry3d& T,
                       const Vector6d& u, double step, double max_correspondence_m) {
  const Eigen::Isometry3d poses[3] = {se3_exp(-step * u) * T, T, se3_exp(step * u) * T};
  double second_difference = 0;
  std::size_t n = 0;
  VoxelMap::Neighbour nn;
  for (const Eigen::Vector3d& s : source) {
    // The correspondence at T first. A moved point with no map point in reach keeps that
    // one's plane when the plane lies across the direction in a planar patch of the map (a
    // wall it moved off by more than the search radius: the move is real); otherwise (a sparse
    // floor ring out of reach, whose fitted normal may point anywhere) it says nothing.
    const Eigen::Vector3d p0 = poses[1] * s;
    if (!map.nearest(p0, max_correspondence_m, nn) || nn.normal.isZero(0)) continue;
    const Eigen::Vector3d q0 = nn.point;
    const Eigen::Vector3d n0 = nn.normal;
    const VoxelMap::Shape& around = map.shape(nn.voxel);
    const bool across = std::abs(n0.dot(u.head<3>())) >= kAcrossCos && around.planar &&
                        std::abs(around.normal.dot(u.head<3>())) >= kAcrossCos;
    double r2[3];
    int k = 0;
    for (; k < 3; ++k) {
      const Eigen::Vector3d p = poses[k] * s;
      double r = 0;
      if (k != 1 && map.nearest(p, max_correspondence_m, nn) && !nn.normal.isZero(0)) {
        r = nn.normal.dot(p - nn.point);
      } else if (k == 1 || across) {
        r = n0.dot(p - q0);
      } else {
        break;
      }
      r2[k] = r * r;
    }
    if (k < 3) continue;
    second_difference += r2[0] + r2[2] - 2.0 * r2[1];
    ++n;
  }
  return n > 0 ? second_difference / (2.0 * step * step * static_cast<double>(n)) : 0.0;
}

double probed(std::span<const Eigen::Vector3d> source, const VoxelMap& map, const Eigen::Isometry3d& T,
              const Vector6d& u, double step, double max_correspondence_m) {
  return std::min(curvature_along(source, map, T, u, step, max_correspondence_m),
                  curvature_along(source, map, T, u, 2.0 * step, max_correspondence_m));
}

}  // namespace

DirectionMatrix probe_constraint(std::span<const Eigen::Vector3d> source, const VoxelMap& map,
                                 const Eigen::Isometry3d& T, const Directions& directions, double step,
                                 double max_correspondence_m) noexcept {
  const Eigen::Index k = directions.cols();
  DirectionMatrix M(k, k);
  for (Eigen::Index a = 0; a < k; ++a) {
    M(a, a) = probed(source, map, T, directions.col(a), step, max_correspondence_m);
  }
  // u = (a + b) / sqrt(2): u^T M u = (M_aa + M_bb) / 2 + M_ab.
  for (Eigen::Index a = 0; a < k; ++a) {
    for (Eigen::Index b = a + 1; b < k; ++b) {
      const Vector6d u = (directions.col(a) + directions.col(b)) / std::sqrt(2.0);
      M(a, b) = M(b, a) = probed(source, map, T, u, step, max_correspondence_m) - 0.5 * (M(a, a) + M(b, b));
    }
  }
  return M;
}

}  // namespace edgepose::est
