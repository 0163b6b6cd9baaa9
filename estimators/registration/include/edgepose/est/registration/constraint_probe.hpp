// SPDX-License-Identifier: Apache-2.0
/// How much a registration's cost really rises along weak directions: the point-to-plane cost
/// with every correspondence searched again at the pose moved by +-step along them. The
/// Gauss-Newton constraint sum(J J^T) keeps the correspondences fixed, so a normal tilted by
/// fit noise (a floor's, at grazing incidence) adds a constraint along a smooth tunnel's axis
/// that is not there: moved along the axis, each point finds another floor point as close as
/// before, and the cost stays flat. A real surface across the direction (a support arch, a
/// far steel set) raises it as the linearised constraint says.
#pragma once

#include <Eigen/Geometry>
#include <span>

#include "edgepose/est/registration/se3.hpp"
#include "edgepose/est/registration/voxel_map.hpp"

namespace edgepose::est {

/// Up to three orthonormal directions in [t; r] coordinates, one per column.
using Directions = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3>;
/// A symmetric matrix over those directions.
using DirectionMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;

/// The re-associated constraint over `directions`: for each direction u among them and their
/// pairwise sums, the second difference of the mean squared point-to-plane residual over
/// `source` (moved by T into the map) at T moved by -step, 0 and +step along u, over step^2
/// and halved. A point moved out of the map's reach keeps its plane at T if that lies across
/// u in a planar patch of the map (a wall it moved off), and is left out otherwise (a sparse
/// ring, whose fitted normal may point anywhere). For correspondences that stay put this is
/// D^T (sum(J J^T) / n) D, in the units of the constraint's eigenvalues. The smaller of the
/// values at `step` and 2 `step` is taken for each: a map of a few sweeps repeats their ring
/// pattern, and a cost periodic in the shift curves at one scale where a real surface curves
/// at both. Never allocates.
DirectionMatrix probe_constraint(std::span<const Eigen::Vector3d> source, const VoxelMap& map,
                                 const Eigen::Isometry3d& T, const Directions& directions, double step,
                                 double max_correspondence_m) noexcept;

}  // namespace edgepose::est
