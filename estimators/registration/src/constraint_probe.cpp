// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/constraint_probe.hpp"

#include <algorithm>
#include <cmath>

namespace edgepose::est {

namespace {

// A plane whose normal is within 60 deg of the direction lies across it.
constexpr double kAcrossCos = 0.5;

// Second differences of the mean squared residual along unit u at `step` and 2 `step`,
// halved, over their step^2; the smaller of the two (see the header).
double probed(std::span<const Eigen::Vector3d> source, const VoxelMap& map, const Eigen::Isometry3d& T,
              const Vector6d& u, double step, double max_correspondence_m) {
  const Eigen::Isometry3d moved[4] = {se3_exp(-step * u) * T, se3_exp(step * u) * T, se3_exp(-2.0 * step * u) * T,
                                      se3_exp(2.0 * step * u) * T};
  double second_difference[2] = {0, 0};
  std::size_t n[2] = {0, 0};
  VoxelMap::Neighbour nn;
  for (const Eigen::Vector3d& s : source) {
    // The correspondence at T first. A moved point with no map point in reach keeps that
    // one's plane when the plane lies across the direction in a planar patch of the map (a
    // wall it moved off by more than the search radius: the move is real); otherwise (a sparse
    // floor ring out of reach, whose fitted normal may point anywhere) it says nothing.
    const Eigen::Vector3d p0 = T * s;
    if (!map.nearest(p0, max_correspondence_m, nn) || nn.normal.isZero(0)) continue;
    const Eigen::Vector3d q0 = nn.point;
    const Eigen::Vector3d n0 = nn.normal;
    const double r0 = n0.dot(p0 - q0);
    bool across = std::abs(n0.dot(u.head<3>())) >= kAcrossCos;
    if (across) {  // the voxel's plane fit only where it can matter: it is the costly part
      const VoxelMap::Shape& around = map.shape(nn.voxel);
      across = around.planar && std::abs(around.normal.dot(u.head<3>())) >= kAcrossCos;
    }
    double r2[4];
    bool measured[4];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = moved[k] * s;
      double r = n0.dot(p - q0);
      measured[k] = across;
      if (map.nearest(p, max_correspondence_m, nn) && !nn.normal.isZero(0)) {
        r = nn.normal.dot(p - nn.point);
        measured[k] = true;
      }
      r2[k] = r * r;
    }
    for (int scale = 0; scale < 2; ++scale) {
      if (!measured[2 * scale] || !measured[2 * scale + 1]) continue;
      second_difference[scale] += r2[2 * scale] + r2[2 * scale + 1] - 2.0 * r0 * r0;
      ++n[scale];
    }
  }
  double value = 0;
  for (int scale = 0; scale < 2; ++scale) {
    const double h = (scale + 1) * step;
    const double v = n[scale] > 0 ? second_difference[scale] / (2.0 * h * h * static_cast<double>(n[scale])) : 0.0;
    value = scale == 0 ? v : std::min(value, v);
  }
  return value;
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
