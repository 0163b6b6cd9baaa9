// SPDX-License-Identifier: Apache-2.0
#include "trajectory_metrics.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

core::Result<Trajectory> read_kitti_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) return fail(make_error(Errc::not_found, "trajectory", "%s: cannot open", path.c_str()));
  Trajectory poses;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ss(line);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) {
      if (!(ss >> m(i / 4, i % 4))) {
        return fail(make_error(Errc::corrupt_data, "trajectory", "%s:%zu: value %d of 12 is missing or not a number",
                               path.c_str(), number, i + 1));
      }
    }
    Eigen::Isometry3d T;
    T.matrix() = m;
    poses.push_back(T);
  }
  if (poses.empty()) return fail(make_error(Errc::corrupt_data, "trajectory", "%s: no poses", path.c_str()));
  return poses;
}

namespace {

double rotation_angle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

// Best rigid transform mapping the estimate's positions onto the ground truth's (Umeyama 1991,
// Eq. 38-42, without scale).
Eigen::Isometry3d align_positions(const Trajectory& est, const Trajectory& gt) {
  Eigen::Vector3d mu_e = Eigen::Vector3d::Zero(), mu_g = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    mu_e += est[i].translation();
    mu_g += gt[i].translation();
  }
  mu_e /= static_cast<double>(est.size());
  mu_g /= static_cast<double>(gt.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) S += (gt[i].translation() - mu_g) * (est[i].translation() - mu_e).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  T.translation() = mu_g - T.linear() * mu_e;
  return T;
}

}  // namespace

core::Result<TrajectoryErrors> evaluate_trajectory(const Trajectory& est, const Trajectory& gt) {
  if (est.size() != gt.size() || est.size() < 2) {
    return fail(make_error(Errc::invalid_argument, "trajectory", "estimate has %zu poses, ground truth %zu (need equal, >= 2)",
                           est.size(), gt.size()));
  }
  TrajectoryErrors e;
  e.poses = est.size();
  std::vector<double> distance(gt.size(), 0.0);  // along the ground truth
  for (std::size_t i = 1; i < gt.size(); ++i) {
    distance[i] = distance[i - 1] + (gt[i].translation() - gt[i - 1].translation()).norm();
  }
  e.path_length_m = distance.back();

  const Eigen::Isometry3d A = align_positions(est, gt);
  double sq = 0, sq_aligned = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    sq += (est[i].translation() - gt[i].translation()).squaredNorm();
    sq_aligned += ((A * est[i]).translation() - gt[i].translation()).squaredNorm();
  }
  e.ate_rmse_m = std::sqrt(sq / static_cast<double>(est.size()));
  e.ate_rmse_aligned_m = std::sqrt(sq_aligned / static_cast<double>(est.size()));
  e.final_drift_m = (est.back().translation() - gt.back().translation()).norm();
  constexpr double kStepM = 0.01;
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const Eigen::Vector3d truth = gt[i].translation() - gt[i - 1].translation();
    if (truth.norm() <= kStepM) continue;
    const double along = (est[i].translation() - est[i - 1].translation()).dot(truth.normalized());
    if (along < -kStepM) ++e.backward_steps;
    if (along < 0.5 * truth.norm()) ++e.stalled_steps;
  }

  // KITTI devkit relative errors: from every 10th frame, the segment that first reaches each length.
  if (e.path_length_m >= 800) {
    e.segment_lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  } else {
    for (double f : {0.1, 0.2, 0.3, 0.4, 0.5}) e.segment_lengths_m.push_back(f * e.path_length_m);
  }
  double t_sum = 0, r_sum = 0;
  std::size_t n = 0;
  for (std::size_t first = 0; first < gt.size(); first += 10) {
    for (double length : e.segment_lengths_m) {
      if (length <= 0) continue;
      std::size_t last = first;
      while (last < gt.size() && distance[last] - distance[first] < length) ++last;
      if (last == gt.size()) continue;
      const Eigen::Isometry3d d_gt = gt[first].inverse() * gt[last];
      const Eigen::Isometry3d d_est = est[first].inverse() * est[last];
      const Eigen::Isometry3d err = d_gt.inverse() * d_est;
      t_sum += err.translation().norm() / length;
      r_sum += rotation_angle(err.rotation()) / length;
      ++n;
    }
  }
  if (n > 0) {
    e.rpe_translation_pct = 100.0 * t_sum / static_cast<double>(n);
    e.rpe_rotation_deg_per_m = r_sum / static_cast<double>(n) * 180.0 / 3.14159265358979323846;
  }
  return e;
}

}  // namespace edgepose::tools
