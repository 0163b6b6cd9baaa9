// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace edgepose::est {

namespace {
constexpr double kDegenerateVariance = 1e6;
// Below this many correspondences the registration cannot be trusted at all.
constexpr std::size_t kMinCorrespondences = 50;
// More rotation than this between prediction and result in one sweep is a failed registration.
constexpr double kMaxRotationJumpRad = 0.2;
// Deskews are done again when the motion they used and a better estimate move the sweep's
// end apart by more than this. The registration sample, inside the registration
// (IcpDeskew), at 1.5 cm / 0.075 deg; the map sample, once the registration has ended, at
// 3 cm / 0.15 deg. A second registration after a new deskew (the design before) let the
// estimate creep along weakly constrained directions: at 2 cm / 0.1 deg it scored 0.127 /
// 0.106 % on two mixed roadways, 3 cm 0.073 / 0.064 %, 8 cm 0.183 / 0.154 % (the deskew then
// lags the motion). Deskewing inside one registration at 3 cm scored 0.029 % over six mixed
// roadways, 1.5 cm 0.026 % (docs/lidar-odometry.md).
constexpr double kIcpRedeskewM = 0.015;
constexpr double kIcpRedeskewRad = 0.075 * 3.14159265358979323846 / 180.0;
constexpr double kMapRedeskewM = 0.03;
constexpr double kMapRedeskewRad = 0.15 * 3.14159265358979323846 / 180.0;

// The translation of the first direction that the probe found degenerate and that is
// mostly a translation (zero: none). Only those: a direction the constraint matrix itself
// calls degenerate is weak but real (the arched roadway's height: 0.001), and holding it at
// a higher bar would keep it held where it is seen.
Eigen::Vector3d held_translation(const Degeneracy& d) {
  for (int i = d.degenerate_count - d.probed_count; i < d.degenerate_count; ++i) {
    if (mostly_translation(d.eigenvectors.col(i))) return d.eigenvectors.col(i).head<3>().normalized();
  }
  return Eigen::Vector3d::Zero();
}

// Whether every translation the registration saw is constrained beyond what would let a
// held direction go: only such a sweep's motion is a velocity to hold a direction at.
bool clearly_constrained(const Degeneracy& d, const IcpConfig& icp) {
  if (d.degenerate_count > 0) return false;
  for (int i = 0; i < 6; ++i) {
    if (mostly_translation(d.eigenvectors.col(i)) && d.eigenvalues(i) < icp.probe_release * icp.probe_threshold) return false;
  }
  return true;
}

// A motion is trusted (the velocity a held direction keeps) only on the third sweep in a row
// on which every translation was clearly constrained. In the featureless box a young map lets
// the weakest probe read just above the release bar on one or two sweeps, and what the
// registration slid there was held for the rest of the flight: seed 31 held 2 cm a sweep
// backwards (196 backward steps in 200), seed 11 0.9 m a sweep forwards. A run of three
// (or five: the same on twelve box seeds, measured before trust() went per direction) has
// them stand still; the mixed roadway's smooth stretch begins after hundreds of such sweeps.
constexpr int kTrustedRun = 3;
// And only along the directions such a sweep constrains by at least this much (the prior's
// gate calls a direction below it weak, Config::prior_gate_constraint): the box's floor
// normals, tilted in a young map, claim up to 0.045 along its axis on sweeps that clear the
// release bar, and the arched roadway's weakest translation, its height, scores a median
// 0.0017 (mixed roadway) where its axis scores 0.19: their motions are trusted apart.
constexpr double kTrustedConstraint = 0.06;
// A translation counts as measured (LidarOdometry::gate) once trusted motions have been taken
// along it with a summed weight of at least this: half of one taken along it exactly.
constexpr double kMeasured = 0.5;

void reserve_all(std::vector<Eigen::Vector3d>& v, std::size_t n) { v.reserve(n); }
}  // namespace

LidarOdometry::LidarOdometry(const Config& config, const Capacity& capacity)
    : config_(config),
      capacity_(capacity),
      grid_(capacity.max_points),
      normals_(config.normals, capacity.max_points),
      nearest_(capacity.max_points),
      map_({config.voxel_m, config.max_points_per_voxel, config.map_radius_m, config.normal_radius_m, config.map_spacing_m}, capacity.max_map_voxels),
      threshold_({config.threshold.initial_threshold_m, config.threshold.min_motion_m, config.max_range_m,
                  config.threshold.max_threshold_m}) {
  reserve_all(ws_.sample_raw, capacity.max_points);
  ws_.sample_times.reserve(capacity.max_points);
  ws_.sample_index.reserve(capacity.max_points);
  reserve_all(ws_.raw_points, capacity.max_points);
  reserve_all(ws_.first_points, capacity.max_points);
  ws_.raw_times.reserve(capacity.max_points);
  ws_.first_times.reserve(capacity.max_points);
  reserve_all(ws_.map_points, capacity.max_points);
  reserve_all(ws_.icp_points, capacity.max_points);
  reserve_all(ws_.world_points, capacity.max_points);
  ws_.normals.reserve(capacity.max_points);
  ws_.ranges.reserve(capacity.max_points);
  ws_.icp_index.reserve(capacity.max_points);
  ws_.icp_times.reserve(capacity.max_points);
  ws_.icp_normals.reserve(capacity.max_points);
}

void LidarOdometry::reset() noexcept {
  map_.clear();
  threshold_.reset();
  pose_.setIdentity();
  last_delta_.setIdentity();
  trusted_delta_.setIdentity();
  last_mapped_.setIdentity();
  first_ = true;
  second_ = false;
  held_direction_.setZero();
  clear_run_ = 0;
  measured_.setZero();
  start_up_held_ = {};
  seen_degenerate_ = false;
}

std::size_t LidarOdometry::crop(const core::PointsView& sweep) noexcept {
  ws_.raw_points.clear();
  ws_.raw_times.clear();
  std::size_t dropped = 0;
  const double min_sq = config_.min_range_m * config_.min_range_m;
  const double max_sq = config_.max_range_m * config_.max_range_m;
  const bool box = (config_.self_box_min_m.array() < config_.self_box_max_m.array()).all();
  for (const core::Point& pt : sweep.points) {
    const Eigen::Vector3d p(pt.x_m, pt.y_m, pt.z_m);
    const double r2 = p.squaredNorm();
    if (!(r2 >= min_sq && r2 <= max_sq)) continue;  // also drops NaN
    if (box && (p.array() > config_.self_box_min_m.array()).all() && (p.array() < config_.self_box_max_m.array()).all()) continue;
    if (ws_.raw_points.size() == capacity_.max_points) {
      ++dropped;
      continue;
    }
    ws_.raw_points.push_back(p);
    ws_.raw_times.push_back(pt.t_rel_s);
  }
  // Without point times they come from the azimuth, for the map sample only (prepare()).
  ws_.times_from_azimuth = !sweep.has(core::kFieldTime);
  return dropped;
}

std::size_t LidarOdometry::prepare(std::span<const Eigen::Vector3d> points, std::span<const float> times_s,
                                   const Vector6d& twist_per_s) noexcept {
  // Two samples of the sweep (KISS-ICP Sec. III-B): a fine one for the map, a coarse one to
  // register. The fine one is taken from the points as measured and deskewed on its own, so a
  // second deskew with the measured motion moves the same points again (redeskew()).
  const std::size_t dropped = grid_.select(points, config_.map_sample_m, ws_.sample_index).dropped;
  ws_.sample_raw.clear();
  ws_.sample_times.clear();
  for (const std::int32_t i : ws_.sample_index) {
    ws_.sample_raw.push_back(points[static_cast<std::size_t>(i)]);
    ws_.sample_times.push_back(times_s[static_cast<std::size_t>(i)]);
  }
  if (ws_.times_from_azimuth && !points.empty()) {
    times_from_azimuth(ws_.sample_raw, std::atan2(points[0].y(), points[0].x()), config_.sweep_period_s, config_.spin,
                       ws_.sample_times);
  }
  if (config_.outlier_radius_m > 0) {
    grid_.keep_connected(ws_.sample_raw, config_.outlier_radius_m, config_.outlier_min_neighbours, ws_.sample_index);
    std::size_t kept = 0;
    for (const std::int32_t i : ws_.sample_index) {
      ws_.sample_raw[kept] = ws_.sample_raw[static_cast<std::size_t>(i)];  // i >= kept: in place
      ws_.sample_times[kept++] = ws_.sample_times[static_cast<std::size_t>(i)];
    }
    ws_.sample_raw.resize(kept);  // shrinking never allocates
    ws_.sample_times.resize(kept);
  }
  ws_.map_points.assign(ws_.sample_raw.begin(), ws_.sample_raw.end());  // within capacity: no allocation
  if (config_.deskew) deskew(ws_.map_points, ws_.sample_times, twist_per_s);
  map_twist_ = twist_per_s;
  icp_twist_ = twist_per_s;
  // Normals in the sensor frame from the fine sample, fitted only where needed: the map's in
  // add_to_map() for the ~10 % of points the map takes, the coarse sample's here only for
  // GICP or the normal agreement test.
  normals_.index(ws_.map_points);
  grid_.select(ws_.map_points, config_.scan_sample_m, ws_.icp_index);
  ws_.icp_normals.clear();
  if (config_.icp.method == IcpMethod::gicp || config_.icp.normal_agreement_cos > 0) {
    for (const std::int32_t i : ws_.icp_index) ws_.icp_normals.push_back(normals_.normal_at(static_cast<std::size_t>(i)));
  }
  gather_icp_points();
  return dropped;
}

void LidarOdometry::redeskew(const Vector6d& twist_per_s) noexcept {
  // The correction is a fraction of a degree: the coarse sample keeps its normals.
  ws_.map_points.assign(ws_.sample_raw.begin(), ws_.sample_raw.end());
  deskew(ws_.map_points, ws_.sample_times, twist_per_s);
  normals_.index(ws_.map_points);
  map_twist_ = twist_per_s;
}

void LidarOdometry::deskew_icp_points(const Vector6d& twist_per_s) noexcept {
  // In place, the same points in the same storage: the registration's view of them holds.
  for (std::size_t j = 0; j < ws_.icp_points.size(); ++j) {
    ws_.icp_points[j] = ws_.sample_raw[static_cast<std::size_t>(ws_.icp_index[j])];
  }
  deskew(ws_.icp_points, ws_.icp_times, twist_per_s);
  icp_twist_ = twist_per_s;
}

bool LidarOdometry::differs(const Vector6d& a, const Vector6d& b, double tolerance_m, double tolerance_rad) const noexcept {
  const Vector6d change = (a - b) * config_.sweep_period_s;
  return change.head<3>().norm() > tolerance_m || change.tail<3>().norm() > tolerance_rad;
}

bool LidarOdometry::IcpDeskew::update(const Eigen::Isometry3d& T_map_source) noexcept {
  LidarOdometry& o = odometry_;
  if (!o.config_.deskew || !T_map_source.matrix().allFinite()) return false;
  const Vector6d twist = se3_log(o.pose_.inverse() * T_map_source) / o.dt_s_;
  if (!o.differs(twist, o.icp_twist_, kIcpRedeskewM, kIcpRedeskewRad)) return false;
  o.deskew_icp_points(twist);
  return true;
}

void LidarOdometry::gather_icp_points() noexcept {
  ws_.icp_points.clear();
  ws_.icp_times.clear();
  for (const std::int32_t i : ws_.icp_index) {
    ws_.icp_points.push_back(ws_.map_points[static_cast<std::size_t>(i)]);
    ws_.icp_times.push_back(ws_.sample_times[static_cast<std::size_t>(i)]);
  }
}

std::size_t LidarOdometry::add_to_map(const Eigen::Isometry3d& pose) noexcept {
  ws_.world_points.clear();
  ws_.ranges.clear();
  ws_.normals.clear();
  const Eigen::Matrix3f R = pose.linear().cast<float>();
  for (std::size_t i = 0; i < ws_.map_points.size(); ++i) {
    if (i + kPrefetchAhead < ws_.map_points.size()) map_.prefetch(pose * ws_.map_points[i + kPrefetchAhead]);
    const Eigen::Vector3d world = pose * ws_.map_points[i];
    const auto range = static_cast<float>(ws_.map_points[i].norm());
    // Only what the map would store goes on (most of a sweep repeats what it holds), and
    // only that needs a normal.
    if (!map_.accepts(world, range)) continue;
    Eigen::Vector3f normal = normals_.normal_at(i);
    if (!normal.isZero(0)) {
      normal = R * normal;
    } else {
      // Not a plane in this sweep alone: try the rings earlier sweeps left around it.
      Eigen::Vector3d fitted;
      const double radius = std::clamp(config_.normals.radius_per_range * static_cast<double>(range),
                                       config_.normals.min_radius_m, config_.normals.max_radius_m);
      if (map_.fit_normal(world, std::min(radius, config_.voxel_m), fitted)) normal = fitted.cast<float>();
    }
    ws_.world_points.push_back(world);  // within capacity: no allocation
    ws_.ranges.push_back(range);
    ws_.normals.push_back(normal);
  }
  const std::size_t dropped = map_.add(ws_.world_points, ws_.normals, ws_.ranges);
  map_.evict_far_from(pose.translation());
  return dropped;
}

IcpResult LidarOdometry::register_sweep(const Eigen::Isometry3d& initial, double threshold_m,
                                        double degeneracy_threshold) noexcept {
  const double kernel_m = config_.kernel_scale_m > 0 ? config_.kernel_scale_m : threshold_m / 3.0;
  IcpConfig icp = config_.icp;
  icp.degeneracy_threshold = degeneracy_threshold;
  icp.held_direction = held_direction_;
  return align(ws_.icp_points, map_, initial, threshold_m, kernel_m, icp, ws_.icp_normals, &nearest_, &icp_deskew_);
}

LidarOdometry::Held LidarOdometry::gate(IcpResult& icp, const Eigen::Isometry3d& predicted, double gate_m,
                                        bool unmeasured_only) const noexcept {
  Held held;
  for (int i = 0; i < 6; ++i) {
    // Not a break: a probed direction's value stands in for its eigenvalue, out of order
    // (a direction before a held one is then reported degenerate with it: said, not hidden).
    if (icp.degeneracy.eigenvalues(i) >= config_.prior_gate_constraint) continue;
    if (!mostly_translation(icp.degeneracy.eigenvectors.col(i))) continue;  // the gate is on position
    const Eigen::Vector3d d = icp.degeneracy.eigenvectors.col(i).head<3>().normalized();
    if (unmeasured_only && d.dot(measured_ * d) >= kMeasured) continue;
    const double moved = d.dot(icp.T_map_source.translation() - predicted.translation());
    const double excess = moved - std::clamp(moved, -gate_m, gate_m);
    if (excess == 0) continue;
    icp.T_map_source.translation() -= excess * d;
    held.directions[held.count++] = d;
    // Along it the pose now rests on the prediction: reported (and its variance) as degenerate.
    icp.degeneracy.degenerate_count = std::max(icp.degeneracy.degenerate_count, i + 1);
  }
  return held;
}

void LidarOdometry::trust(const Eigen::Isometry3d& delta, const Degeneracy& d) noexcept {
  // The translation constraint of the registration, in the lidar frame of the last sweep
  // (delta's): the eigenvectors that are mostly translations, weighted by their eigenvalues.
  Eigen::Matrix3d constraint = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Vector6d v = d.eigenvectors.col(i);
    if (!mostly_translation(v)) continue;
    const Eigen::Vector3d u = pose_.linear().transpose() * v.head<3>().normalized();
    constraint += d.eigenvalues(i) * u * u.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(constraint);
  const Eigen::Vector3d change = delta.translation() - trusted_delta_.translation();
  for (int k = 0; k < 3; ++k) {
    if (eig.eigenvalues()(k) < kTrustedConstraint) continue;
    const Eigen::Vector3d u = eig.eigenvectors().col(k);
    trusted_delta_.translation() += u * u.dot(change);
    const Eigen::Vector3d world = pose_.linear() * u;
    measured_ += world * world.transpose();
  }
  trusted_delta_.linear() = delta.linear();
}

LidarOdometry::Result LidarOdometry::update(const core::PointsView& sweep, const std::optional<Prior>& prior) noexcept {
  Result result;
  result.points_in = sweep.size();
  result.points_dropped = crop(sweep);

  // Time between sweeps turns the last motion into a twist per second for deskewing.
  const std::int64_t stamp = sweep.meta.stamp.t_sample_ns;
  const double dt_s = (!first_ && stamp > last_stamp_ns_) ? static_cast<double>(stamp - last_stamp_ns_) * 1e-9
                                                          : config_.sweep_period_s;
  last_stamp_ns_ = stamp;
  dt_s_ = dt_s;

  if (first_) {
    // No motion is known yet: the sweep is mapped as measured and kept, to be deskewed and
    // mapped again once the second sweep has given a velocity.
    ws_.first_points.assign(ws_.raw_points.begin(), ws_.raw_points.end());
    ws_.first_times.assign(ws_.raw_times.begin(), ws_.raw_times.end());
    result.points_dropped += prepare(ws_.raw_points, ws_.raw_times, Vector6d::Zero());
    result.points_used = ws_.icp_points.size();
    result.converged = true;
    pose_.setIdentity();
    last_delta_.setIdentity();
    result.points_dropped += add_to_map(pose_);
    result.mapped = true;
    last_mapped_ = pose_;
    first_ = false;
    second_ = true;
    return result;
  }

  const Eigen::Isometry3d predicted_delta = prior ? prior->delta : last_delta_;
  const Vector6d predicted_twist = se3_log(predicted_delta) / dt_s;
  result.points_dropped += prepare(ws_.raw_points, ws_.raw_times, predicted_twist);
  result.points_used = ws_.icp_points.size();

  const Eigen::Isometry3d predicted = pose_ * predicted_delta;
  result.threshold_m = threshold_.threshold_m();
  // A constant-velocity guess is worth less than a weak registration; an external prior more,
  // and it gates the registration (with the degeneracy analysis on: 0 turns both off).
  // Without one, once a registration has found a direction it cannot see, a weak translation
  // keeps the guess until a trusted motion has measured it.
  const bool analysed = config_.icp.degeneracy_threshold > 0;
  const double degeneracy = prior && analysed ? config_.prior_degeneracy_threshold : config_.icp.degeneracy_threshold;
  Held start_up_held;  // what the start-up hold held, for the velocity it keeps
  const auto gate_registration = [&](IcpResult& registered) {
    if (!analysed) return;
    if (prior) {
      gate(registered, predicted, config_.prior_gate_m, false);
      return;
    }
    seen_degenerate_ = seen_degenerate_ || registered.degeneracy.degenerate_count > 0;
    if (seen_degenerate_) start_up_held = gate(registered, predicted, 0.0, true);
  };
  IcpResult icp = register_sweep(predicted, result.threshold_m, degeneracy);
  gate_registration(icp);
  if (config_.deskew && icp.T_map_source.matrix().allFinite()) {
    // The registration deskewed its own sample as it went (IcpDeskew). The map sample is
    // deskewed again with the motion measured when it differs from the predicted one; the
    // second sweep, whose prediction knew nothing, is prepared and registered again, and
    // the first sweep mapped again with the velocity now known.
    const Vector6d measured_twist = se3_log(pose_.inverse() * icp.T_map_source) / dt_s;
    if (second_) {
      map_.clear();
      prepare(ws_.first_points, ws_.first_times, measured_twist);
      add_to_map(pose_);
      prepare(ws_.raw_points, ws_.raw_times, measured_twist);  // its prediction knew nothing: new normals
      icp = register_sweep(icp.T_map_source, result.threshold_m, degeneracy);
      gate_registration(icp);
    } else if (differs(measured_twist, map_twist_, kMapRedeskewM, kMapRedeskewRad)) {
      redeskew(measured_twist);
    }
  }
  second_ = false;
  result.T_world_lidar = icp.T_map_source;
  result.converged = icp.converged;
  result.iterations = icp.iterations;
  result.correspondences = icp.correspondences;
  result.rmse_m = icp.rmse_m;
  result.H = icp.H;
  result.degenerate_axes = degenerate_axes(icp.degeneracy, icp.T_map_source.rotation());
  result.degeneracy = icp.degeneracy;
  threshold_.update(predicted.inverse() * icp.T_map_source);

  // Covariance rmse^2 H^-1 on the constrained subspace; degenerate directions get a huge variance.
  Matrix6d info = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Vector6d v = icp.degeneracy.eigenvectors.col(i);
    const double lambda = icp.degeneracy.eigenvalues(i) * static_cast<double>(std::max<std::size_t>(icp.correspondences, 1));
    const bool degenerate = i < icp.degeneracy.degenerate_count || lambda <= 0;
    const double variance = degenerate ? kDegenerateVariance : std::max(result.rmse_m * result.rmse_m, 1e-6) / lambda;
    info += variance * v * v.transpose();
  }
  result.covariance = info;
  // A registration that lost its surfaces, or jumped beyond what the window allows, is not
  // trusted: hold the prediction and say so, rather than feed a wrong pose into the map.
  const Eigen::Isometry3d jump = predicted.inverse() * icp.T_map_source;
  const Eigen::Isometry3d motion = pose_.inverse() * icp.T_map_source;  // since the last sweep
  const bool implausible = !icp.T_map_source.matrix().allFinite() ||
                           jump.translation().norm() > 2.0 * config_.threshold.max_threshold_m ||
                           Eigen::AngleAxisd(jump.rotation()).angle() > kMaxRotationJumpRad ||
                           motion.translation().norm() > config_.max_speed_m_s * dt_s ||
                           Eigen::AngleAxisd(motion.rotation()).angle() > config_.max_rate_rad_s * dt_s;
  if (icp.correspondences < kMinCorrespondences || implausible) {
    result.status = core::PoseStatus::lost;
    // Coast on the last trusted motion, bounded like a real vehicle's.
    const bool sane_prediction = (pose_.inverse() * predicted).translation().norm() <= config_.max_speed_m_s * dt_s;
    result.T_world_lidar = sane_prediction ? predicted : pose_;
  } else if (result.degenerate_axes != 0) {
    result.status = core::PoseStatus::degenerate;
  }

  // Keep the rotation orthonormal: Isometry3d::inverse() transposes it, and the constant-velocity
  // product pose * (pose_prev^-1 * pose) doubles any skew each sweep.
  result.T_world_lidar.linear() = Eigen::Quaterniond(result.T_world_lidar.linear()).normalized().toRotationMatrix();
  // A lost sweep keeps the last trusted motion for the next prediction.
  if (result.status != core::PoseStatus::lost) {
    // Along a direction held now, or let go now, the velocity stays the one last measured
    // where every direction was clearly seen: a held direction's motion is the prediction's,
    // and a brief release is no measurement either. Otherwise a single slide, on a sweep whose
    // probe flickered above its threshold, becomes the velocity the next hold keeps.
    Eigen::Isometry3d delta = pose_.inverse() * result.T_world_lidar;
    const Eigen::Vector3d held_now = held_translation(icp.degeneracy);
    const Eigen::Vector3d held = held_now.isZero(0) ? held_direction_ : held_now;
    const auto keep_trusted = [&](const Eigen::Vector3d& world) {
      const Eigen::Vector3d u = pose_.linear().transpose() * world;  // in the lidar frame of the last sweep
      delta.translation() += u * u.dot(trusted_delta_.translation() - delta.translation());
    };
    if (!held.isZero(0)) keep_trusted(held);
    // So too along what the start-up hold holds now or held on the last sweep: a direction
    // let go catches up on what it missed while held, and that is no velocity. Kept as one,
    // the featureless box's height (seed 37) caught up 9 cm on a sweep it read 0.065, went on
    // at 10 cm a sweep while held, fell back 20 cm when let go, and its eigenvector, tilted
    // 7 deg into the axis, took the estimate 3.5 cm backwards.
    for (const Eigen::Vector3d& d : start_up_held.all()) keep_trusted(d);
    for (const Eigen::Vector3d& d : start_up_held_.all()) keep_trusted(d);
    start_up_held_ = start_up_held;
    clear_run_ = clearly_constrained(icp.degeneracy, config_.icp) ? clear_run_ + 1 : 0;
    if (clear_run_ >= kTrustedRun) trust(delta, icp.degeneracy);
    last_delta_ = delta;
    held_direction_ = held_now;
  }
  pose_ = result.T_world_lidar;

  // The map takes the fine sample, in world coordinates, once the sensor has moved on
  // enough to see something new: a sweep from nearly the same pose repeats what it holds.
  // A sweep that is not ok always goes in: where the registration is weak, the map keeps
  // the nearest view of the little that constrains it.
  const Eigen::Isometry3d since_mapped = last_mapped_.inverse() * pose_;
  result.mapped = config_.mode == Mode::frame_to_frame || result.status != core::PoseStatus::ok ||
                  since_mapped.translation().norm() >= config_.map_every_m ||
                  Eigen::AngleAxisd(since_mapped.rotation()).angle() >= config_.map_every_rad;
  if (!result.mapped) return result;
  if (config_.mode == Mode::frame_to_frame) map_.clear();
  result.points_dropped += add_to_map(pose_);
  last_mapped_ = pose_;
  return result;
}

core::PoseMsg LidarOdometry::to_pose(const Result& result, const core::FrameMeta& meta, std::uint64_t sequence) noexcept {
  core::PoseMsg pose;
  pose.parent = "odom";
  pose.child = "lidar";
  pose.T_parent_child = result.T_world_lidar;
  pose.covariance = result.covariance;
  pose.status = result.status;
  pose.degenerate_axes = result.degenerate_axes;
  pose.quality = result.points_used > 0 ? static_cast<float>(static_cast<double>(result.correspondences) /
                                                            static_cast<double>(result.points_used))
                                        : 0.0f;
  pose.sequence = sequence;
  pose.t_capture_ns = meta.stamp.t_sample_ns;
  return pose;
}

}  // namespace edgepose::est
