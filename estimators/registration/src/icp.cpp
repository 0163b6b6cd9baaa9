// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/icp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "edgepose/est/registration/constraint_probe.hpp"
#include "edgepose/est/registration/iteration_cycle.hpp"

namespace edgepose::est {

namespace {

// GICP's covariance across a surface relative to along it (Segal et al. use 0.001).
constexpr double kGicpFlatness = 1e-3;
// Poses this close are the same: the correspondences repeat, and so will the steps.
constexpr double kSamePose = 1e-9;
// Directions closer than 45 deg to the one held before are the same one.
constexpr double kHeldCos = 0.7;
// A probed constraint keeping at least this fraction of its linearised one is real.
constexpr double kSurvivingFraction = 0.5;

struct Accumulator {
  Matrix6d H = Matrix6d::Zero();
  // Geometric constraint of the correspondences: n n^T terms of those on planar surfaces only,
  // whatever the residual. A point-to-point Hessian adds identity to the translation block per
  // correspondence and so hides a degenerate direction; a corner voxel is ambiguous.
  Matrix6d constraint = Matrix6d::Zero();
  std::size_t constraint_n = 0;
  Vector6d b = Vector6d::Zero();
  double sum_sq = 0;
  std::size_t n = 0;

  // Adds w * J^T J and w * J^T r for a vector residual with Jacobian [I, -hat(p)] (left perturbation).
  void add_point(const Eigen::Vector3d& p, const Eigen::Vector3d& r, const Eigen::Matrix3d& W) {
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() = -hat(p);
    H.noalias() += J.transpose() * W * J;
    b.noalias() += J.transpose() * W * r;
  }
  // Scalar residual n . (p - q): Jacobian n^T [I, -hat(p)] = [n^T, (p x n)^T].
  static Vector6d plane_jacobian(const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
    Vector6d J;
    J.head<3>() = normal;
    J.tail<3>() = p.cross(normal);
    return J;
  }
  void add_plane(const Vector6d& J, double r, double w) {
    H.noalias() += w * J * J.transpose();
    b.noalias() += w * r * J;
  }
  void add_constraint(const Vector6d& J) {
    constraint.noalias() += J * J.transpose();
    ++constraint_n;
  }
};

void accumulate(std::span<const Eigen::Vector3d> source, std::span<const Eigen::Vector3f> source_normals,
                const VoxelMap& map, const Eigen::Isometry3d& T, double max_corr, double scale, const IcpConfig& config,
                NearestCache* cache, Accumulator& acc) {
  VoxelMap::Neighbour nn;
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (i + kPrefetchAhead < source.size()) map.prefetch(T * source[i + kPrefetchAhead]);
    const Eigen::Vector3d p = T * source[i];
    if (config.method == IcpMethod::ndt) {
      const std::int32_t cell = map.voxel_at(p);
      if (cell < 0) continue;
      const VoxelMap::Shape& s = map.shape(cell);
      if (!s.valid) continue;
      const Eigen::Vector3d r = p - s.mean;
      const double m = r.dot(s.information * r);
      if (m > 9.0 * 3.0) continue;  // beyond ~5 sigma in 3 dof: not this cell's surface
      // Magnusson's score exp(-m / 2) as the IRLS weight of a Mahalanobis residual.
      const double w = std::exp(-0.5 * m);
      acc.add_point(p, r, w * s.information);
      if (s.planar) acc.add_constraint(Accumulator::plane_jacobian(p, s.normal));
      acc.sum_sq += r.squaredNorm();
      ++acc.n;
      continue;
    }
    if (!(cache ? cache->nearest(i, p, nn) : map.nearest(p, max_corr, nn))) continue;
    const Eigen::Vector3d d = p - nn.point;
    bool has_normal = !nn.normal.isZero(0);
    if (has_normal && !source_normals.empty() && !source_normals[i].isZero(0)) {
      has_normal = std::abs(nn.normal.dot(T.linear() * source_normals[i].cast<double>())) >= config.normal_agreement_cos;
    }
    // Of the constraint and of point-to-plane, both only where the map point has a normal.
    const Vector6d J = has_normal ? Accumulator::plane_jacobian(p, nn.normal) : Vector6d::Zero();
    if (has_normal) acc.add_constraint(J);
    if (config.method == IcpMethod::gicp) {
      // Plane-to-plane GICP: each point's covariance is flat along its normal, C = I - (1 - eps) n n^T
      // (Segal, Haehnel, Thrun, RSS 2009, Sec. III-B); a point without a normal is isotropic.
      if (!has_normal) continue;
      Eigen::Matrix3d C = 2.0 * Eigen::Matrix3d::Identity() - (1.0 - kGicpFlatness) * nn.normal * nn.normal.transpose();
      if (!source_normals.empty() && !source_normals[i].isZero(0)) {
        const Eigen::Vector3d ns = T.linear() * source_normals[i].cast<double>();
        C.noalias() -= (1.0 - kGicpFlatness) * ns * ns.transpose();
      }
      const Eigen::Matrix3d M = C.inverse();
      const double r = std::sqrt(d.dot(M * d));
      acc.add_point(p, d, robust_weight(config.kernel, r, scale) * M);
      acc.sum_sq += r * r;
      ++acc.n;
      continue;
    }
    if (config.method == IcpMethod::point_to_plane) {
      // Only points with a normal: a point-to-point fallback would let the lidar's own ring
      // pattern, which moves with the sensor, pull the estimate towards zero motion along a wall.
      if (!has_normal) continue;
      const double r = nn.normal.dot(d);
      acc.add_plane(J, r, robust_weight(config.kernel, std::abs(r), scale));
      acc.sum_sq += r * r;
      ++acc.n;
      continue;
    }
    const double w = robust_weight(config.kernel, d.norm(), scale);
    acc.add_point(p, d, w * Eigen::Matrix3d::Identity());
    acc.sum_sq += d.squaredNorm();
    ++acc.n;
  }
}

// A direction the caller held last time stays held until a probe along it, not along this
// registration's eigenvectors, finds probe_release times probe_threshold: the eigenvectors
// turn between sweeps (early in the box the axis mixes with the weakly seen height, and the
// mix carries the height's constraint), and a weak direction turned away from the held one
// would let it go with nothing measured along it. The held direction goes into the basis as
// the last degenerate one, in place of the constrained eigenvector most along it; the others
// are made orthonormal to it (Gram-Schmidt) and keep their eigenvalues.
void hold_unproven_direction(std::span<const Eigen::Vector3d> source, const VoxelMap& map, const Eigen::Isometry3d& T,
                             double max_correspondence_m, const IcpConfig& config, Degeneracy& d) {
  if (config.held_direction.isZero(0) || d.degenerate_count == 6) return;
  for (int i = 0; i < d.degenerate_count; ++i) {
    const Vector6d v = d.eigenvectors.col(i);
    if (mostly_translation(v) && std::abs(v.head<3>().normalized().dot(config.held_direction)) > kHeldCos) return;
  }
  Directions held(6, 1);
  held.col(0) << config.held_direction.normalized(), Eigen::Vector3d::Zero();
  const double value = probe_constraint(source, map, T, held, config.probe_step_m, max_correspondence_m)(0, 0);
  if (value >= config.probe_release * config.probe_threshold) return;
  int replaced = d.degenerate_count;
  for (int i = d.degenerate_count + 1; i < 6; ++i) {
    if (std::abs(d.eigenvectors.col(i).dot(held.col(0))) > std::abs(d.eigenvectors.col(replaced).dot(held.col(0)))) replaced = i;
  }
  for (int i = replaced; i > d.degenerate_count; --i) {
    d.eigenvectors.col(i) = d.eigenvectors.col(i - 1);
    d.eigenvalues(i) = d.eigenvalues(i - 1);
  }
  d.eigenvectors.col(d.degenerate_count) = held.col(0);
  d.eigenvalues(d.degenerate_count) = value;
  for (int i = 0; i < 6; ++i) {
    Vector6d v = d.eigenvectors.col(i);
    for (int k = 0; k < i; ++k) v -= d.eigenvectors.col(k).dot(v) * d.eigenvectors.col(k);
    d.eigenvectors.col(i) = v.normalized();
  }
  ++d.degenerate_count;
  ++d.probed_count;
}

// The weak translation directions (constraint from the degeneracy threshold up to
// probe_below) are probed together (constraint_probe.hpp) and replaced by the eigenvectors of
// their probed constraint, which then also stands for their eigenvalues. One is degenerate
// when its probed constraint is below probe_threshold (probe_release times that near the
// direction held before) and below half its linearised one: a real weak constraint (the
// arched roadway's height, 0.001) keeps most of itself when probed, normal-fit noise keeps
// none. The estimate then goes back to `initial` along every degenerate direction: the
// per-step projection (Zhang Eq. 8-9) holds each step's own eigenvectors, which turn between
// steps, and the sum of the steps leaks along the degenerate ones.
void probe_weak_directions(std::span<const Eigen::Vector3d> source, const VoxelMap& map,
                           const Eigen::Isometry3d& initial, double max_correspondence_m, const IcpConfig& config,
                           IcpResult& result) {
  Degeneracy& d = result.degeneracy;
  Directions weak(6, 0);
  int weak_index[3];
  for (int i = d.degenerate_count; i < 6 && weak.cols() < 3; ++i) {
    const Vector6d v = d.eigenvectors.col(i);
    if (d.eigenvalues(i) >= config.probe_below) break;
    if (!mostly_translation(v)) continue;  // a step of metres along a rotation means nothing
    weak_index[weak.cols()] = i;
    weak.conservativeResize(Eigen::NoChange, weak.cols() + 1);  // within its fixed maximum: no allocation
    weak.col(weak.cols() - 1) = v;
  }
  if (weak.cols() > 0) {
    const DirectionMatrix probed =
        probe_constraint(source, map, result.T_map_source, weak, config.probe_step_m, max_correspondence_m);
    const Eigen::SelfAdjointEigenSolver<DirectionMatrix> eig(probed);
    Matrix6d vectors = d.eigenvectors;
    Vector6d values = d.eigenvalues;
    int next = d.degenerate_count;
    for (Eigen::Index a = 0; a < weak.cols(); ++a) {
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> e = eig.eigenvectors().col(a);  // no allocation
      double linearised = 0;
      for (Eigen::Index b = 0; b < weak.cols(); ++b) linearised += e(b) * e(b) * d.eigenvalues(weak_index[b]);
      const Vector6d v = weak * e;
      const double value = eig.eigenvalues()(a);
      vectors.col(weak_index[a]) = v;
      values(weak_index[a]) = value;
      const bool was_held = std::abs(v.head<3>().normalized().dot(config.held_direction)) > kHeldCos;
      const double threshold = config.probe_threshold * (was_held ? config.probe_release : 1.0);
      if (!(value < threshold && value < kSurvivingFraction * linearised)) continue;
      for (int i = weak_index[a]; i > next; --i) {  // up behind the degenerate ones, the others in order
        vectors.col(i).swap(vectors.col(i - 1));
        std::swap(values(i), values(i - 1));
      }
      ++next;
    }
    d.eigenvectors = vectors;
    d.eigenvalues = values;
    d.probed_count = next - d.degenerate_count;
    d.degenerate_count = next;
  }
  hold_unproven_direction(source, map, result.T_map_source, max_correspondence_m, config, d);
  if (d.degenerate_count == 0) return;
  Vector6d correction = se3_log(result.T_map_source * initial.inverse());
  Matrix6d keep = Matrix6d::Identity();
  for (int i = 0; i < d.degenerate_count; ++i) {
    const Vector6d v = d.eigenvectors.col(i);
    correction -= v.dot(correction) * v;
    keep -= v * v.transpose();
  }
  d.projection = keep;
  result.T_map_source = se3_exp(correction) * initial;
}

}  // namespace

std::string_view to_string(IcpMethod m) noexcept {
  switch (m) {
    case IcpMethod::point_to_point: return "icp-p2p";
    case IcpMethod::point_to_plane: return "icp-p2l";
    case IcpMethod::ndt: return "ndt";
    case IcpMethod::gicp: return "gicp";
  }
  return "unknown";
}

std::optional<IcpMethod> parse_icp_method(std::string_view name) noexcept {
  for (auto m : {IcpMethod::point_to_point, IcpMethod::point_to_plane, IcpMethod::ndt, IcpMethod::gicp}) {
    if (to_string(m) == name) return m;
  }
  return std::nullopt;
}

IcpResult align(std::span<const Eigen::Vector3d> source, const VoxelMap& map, const Eigen::Isometry3d& initial,
                double max_correspondence_m, double kernel_scale, const IcpConfig& config,
                std::span<const Eigen::Vector3f> source_normals, NearestCache* cache,
                SourceUpdate* source_update) noexcept {
  IcpResult result;
  if (cache) cache->begin(map, max_correspondence_m);
  result.T_map_source = initial;
  IterationCycle cycle(initial, kSamePose);
  for (int it = 0; it < config.max_iterations; ++it) {
    Accumulator acc;
    accumulate(source, source_normals, map, result.T_map_source, max_correspondence_m, kernel_scale, config, cache, acc);
    result.iterations = it + 1;
    result.correspondences = acc.n;
    result.H = acc.H;
    result.rmse_m = acc.n > 0 ? std::sqrt(acc.sum_sq / static_cast<double>(acc.n)) : 0;
    if (acc.n < 6) break;  // fewer residuals than unknowns: keep the prior
    Matrix6d H = acc.H;
    H.diagonal().array() += config.damping;
    Vector6d step = -H.ldlt().solve(acc.b);
    if (!step.allFinite()) break;  // singular system: keep the last good estimate
    if (config.degeneracy_threshold > 0) {
      result.degeneracy = analyse_degeneracy(acc.constraint, acc.constraint_n, config.degeneracy_threshold);
      step = result.degeneracy.projection * step;  // Zhang et al. 2016: no motion along degenerate directions
    }
    result.T_map_source = se3_exp(step) * result.T_map_source;
    if (source_update && source_update->update(result.T_map_source)) continue;  // moved points: step again
    if (step.norm() < config.convergence_step) {
      result.converged = true;
      break;
    }
    if (const int period = cycle.add(result.T_map_source); period > 0) {
      result.T_map_source = cycle.mean(period);  // it would go round again
      result.converged = true;
      break;
    }
  }
  if (config.degeneracy_threshold > 0 && config.probe_below > 0 && result.correspondences >= 6) {
    probe_weak_directions(source, map, initial, max_correspondence_m, config, result);
  }
  return result;
}

}  // namespace edgepose::est
