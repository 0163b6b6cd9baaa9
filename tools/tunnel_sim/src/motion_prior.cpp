// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/motion_prior.hpp"

#include "edgepose/tunnel_sim/hash_random.hpp"

namespace edgepose::tunnel_sim {

Eigen::Isometry3d prior_delta(const TunnelSimulator& sim, int index, const MotionPriorConfig& config) noexcept {
  if (index <= 0) return Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d truth = sim.ground_truth(index - 1).inverse() * sim.ground_truth(index);
  HashRandom random(config.seed, static_cast<std::uint64_t>(index));
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  Eigen::Vector3d rotation_noise;
  Eigen::Vector3d translation_noise;
  for (int i = 0; i < 3; ++i) rotation_noise(i) = random.normal() * config.rotation_sigma_deg * kDegToRad;
  for (int i = 0; i < 3; ++i) translation_noise(i) = random.normal() * config.translation_sigma_m;
  Eigen::Isometry3d prior = truth;
  prior.translation() = (1.0 + config.scale_error) * truth.translation() + translation_noise;
  if (rotation_noise.norm() > 0) {
    prior.linear() = truth.linear() * Eigen::AngleAxisd(rotation_noise.norm(), rotation_noise.normalized()).toRotationMatrix();
  }
  return prior;
}

}  // namespace edgepose::tunnel_sim
