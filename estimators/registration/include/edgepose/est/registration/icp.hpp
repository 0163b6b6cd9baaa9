// SPDX-License-Identifier: Apache-2.0
/// Scan-to-map registration: point-to-point and point-to-plane ICP and NDT in one robust
/// Gauss-Newton loop on SE(3), with degeneracy-aware updates. Never allocates.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string_view>

#include "edgepose/est/registration/degeneracy.hpp"
#include "edgepose/est/registration/nearest_cache.hpp"
#include "edgepose/est/registration/robust_kernel.hpp"
#include "edgepose/est/registration/voxel_map.hpp"

namespace edgepose::est {

enum class IcpMethod : std::uint8_t {
  point_to_point,  ///< r = T p - q, q the nearest map point (Besl & McKay 1992)
  point_to_plane,  ///< r = n . (T p - q), n the normal of map point q (Chen & Medioni 1992)
  ndt,             ///< r = T p - mu with the cell's inverse covariance, score-weighted (Magnusson 2009)
  gicp,            ///< r = T p - q weighted by (C_q + R C_p R^T)^-1, plane-like C from each normal (Segal et al. 2009)
};

std::string_view to_string(IcpMethod m) noexcept;
/// Parses the CLI names: icp-p2p, icp-p2l, ndt, gicp.
std::optional<IcpMethod> parse_icp_method(std::string_view name) noexcept;

struct IcpConfig {
  IcpMethod method = IcpMethod::point_to_plane;
  RobustKernel kernel = RobustKernel::geman_mcclure;
  int max_iterations = 30;
  double convergence_step = 1e-4;   ///< stop when |delta| (m, rad) falls below
  /// Eigenvalues below this of the geometric constraint matrix sum(J J^T) / n, J = [n; p x n]
  /// over correspondences with a normal, are degenerate (0 turns the check off). A
  /// direction seen by a fraction f of the normals scores about f (translation, unitless).
  double degeneracy_threshold = 0.001;
  /// Translation directions scoring from degeneracy_threshold up to probe_below are probed
  /// (constraint_probe.hpp): moved probe_step_m and twice that along them, with every
  /// correspondence searched again, the cost must rise as a constraint of probe_threshold
  /// would, or they are degenerate after all, their constraint an artefact of normal-fit
  /// noise. 0 probe_below: no probe.
  double probe_below = 0.0;
  double probe_step_m = 0.5;
  double probe_threshold = 0.001;
  /// A direction within 45 deg of held_direction (the translation the caller's previous
  /// registration held; zero: none) counts as constrained again only at probe_release times
  /// probe_threshold (a Schmitt trigger): a probe deciding each sweep anew flickers near its
  /// threshold, and every flicker lets the estimate slide along the direction. Where no
  /// weak direction lies near held_direction it is probed along itself, and stays held
  /// (degenerate) below the same bar.
  double probe_release = 5.0;
  Eigen::Vector3d held_direction = Eigen::Vector3d::Zero();
  double damping = 0.0;  ///< Levenberg-Marquardt-style lambda added to H's diagonal (0: Gauss-Newton)
  /// Point-to-plane pairs whose source and map normals differ by more than acos of this are
  /// not the same surface (a face that came into view beside a mapped one): skipped.
  double normal_agreement_cos = 0.8;
};

struct IcpResult {
  Eigen::Isometry3d T_map_source = Eigen::Isometry3d::Identity();
  bool converged = false;
  int iterations = 0;
  std::size_t correspondences = 0;
  double rmse_m = 0;       ///< of the inlier residuals at the last iteration
  Matrix6d H = Matrix6d::Zero();  ///< Gauss-Newton Hessian at the solution, [t; r] left perturbation
  Degeneracy degeneracy;   ///< of the geometric constraint matrix (see IcpConfig)
};

/// Lets a registration move its source points as the estimate changes (a deskew with the
/// motion the estimate implies): called after every step with the new estimate; returns true
/// when it moved them, and the registration then does not stop before its next step.
class SourceUpdate {
 public:
  virtual bool update(const Eigen::Isometry3d& T_map_source) noexcept = 0;

 protected:
  ~SourceUpdate() = default;
};

/// Aligns `source` (points in the source frame) to `map`, starting from `initial`.
/// Correspondences farther than max_correspondence_m are rejected; kernel_scale sets the
/// robust kernel's width (KISS-ICP uses a third of the threshold). `source_normals`, when not
/// empty, holds one normal per source point (zero: none) for the normal agreement test.
/// With a `cache`, nearest-neighbour searches that provably still hold are reused between
/// iterations (same result, less work). With a `source_update`, the source points may move
/// after any step; the cache then searches again those that moved too far.
IcpResult align(std::span<const Eigen::Vector3d> source, const VoxelMap& map, const Eigen::Isometry3d& initial,
                double max_correspondence_m, double kernel_scale, const IcpConfig& config,
                std::span<const Eigen::Vector3f> source_normals = {}, NearestCache* cache = nullptr,
                SourceUpdate* source_update = nullptr) noexcept;

}  // namespace edgepose::est
