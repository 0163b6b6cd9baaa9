// SPDX-License-Identifier: Apache-2.0
// Hand-eye calibration around cv::calibrateHandEye (AX = XB: Tsai-Lenz 1989, Park-Martin 1994,
// Horaud-Dornaika 1995, Andreff 1999, Daniilidis 1999) and cv::calibrateRobotWorldHandEye
// (AX = ZB: Shah 2013, Li 2010), with the frames named and the input checked first.
#include "edgepose/calibrate/hand_eye.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <vector>

namespace edgepose::calib {

namespace {

constexpr const char* kWhere = "hand_eye";
constexpr double kDeg = 180.0 / std::numbers::pi;

// H_i such that every robot motion is A_ij = H_j^-1 H_i (derivation in docs/calibration.md):
// eye-in-hand T_base_target = G_i X C_i is constant, so G_j^-1 G_i X = X C_j C_i^-1 (H = G);
// eye-to-hand T_gripper_target = G_i^-1 X C_i is constant, so G_j G_i^-1 X = X C_j C_i^-1 (H = G^-1).
Eigen::Isometry3d robot_h(const Eigen::Isometry3d& T_base_gripper, HandEyeMode mode) {
  return mode == HandEyeMode::eye_in_hand ? T_base_gripper : T_base_gripper.inverse();
}

void to_cv(const Eigen::Isometry3d& T, cv::Mat& R, cv::Mat& t) {
  R.create(3, 3, CV_64F);
  t.create(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = T.linear()(r, c);
    t.at<double>(r) = T.translation()(r);
  }
}

core::Result<Eigen::Isometry3d> from_cv(const cv::Mat& R, const cv::Mat& t) {
  if (R.rows != 3 || R.cols != 3 || t.total() != 3 || !cv::checkRange(R) || !cv::checkRange(t)) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "OpenCV returned no finite solution"));
  }
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = R.at<double>(r, c);
  }
  // Re-orthonormalise (some solvers return a matrix a few 1e-9 off SO(3)).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(M).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  return T;
}

}  // namespace

std::string_view to_string(HandEyeMode m) noexcept { return m == HandEyeMode::eye_in_hand ? "eye-in-hand" : "eye-to-hand"; }

std::string_view to_string(HandEyeMethod m) noexcept {
  switch (m) {
    case HandEyeMethod::tsai: return "tsai";
    case HandEyeMethod::park: return "park";
    case HandEyeMethod::horaud: return "horaud";
    case HandEyeMethod::andreff: return "andreff";
    case HandEyeMethod::daniilidis: return "daniilidis";
    case HandEyeMethod::shah: return "shah";
    case HandEyeMethod::li: return "li";
  }
  return "?";
}

std::optional<HandEyeMode> parse_hand_eye_mode(std::string_view s) noexcept {
  if (s == "eye-in-hand") return HandEyeMode::eye_in_hand;
  if (s == "eye-to-hand") return HandEyeMode::eye_to_hand;
  return std::nullopt;
}

std::optional<HandEyeMethod> parse_hand_eye_method(std::string_view s) noexcept {
  for (HandEyeMethod m : {HandEyeMethod::tsai, HandEyeMethod::park, HandEyeMethod::horaud, HandEyeMethod::andreff,
                          HandEyeMethod::daniilidis, HandEyeMethod::shah, HandEyeMethod::li}) {
    if (s == to_string(m)) return m;
  }
  return std::nullopt;
}

double rotation_angle_deg(const Eigen::Matrix3d& R) noexcept {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * kDeg;
}

HandEyeResiduals hand_eye_residuals(std::span<const Eigen::Isometry3d> T_base_gripper,
                                    std::span<const Eigen::Isometry3d> T_cam_target, HandEyeMode mode,
                                    const Eigen::Isometry3d& X) {
  HandEyeResiduals r;
  const std::size_t n = std::min(T_base_gripper.size(), T_cam_target.size());
  double sum_t2 = 0, sum_r2 = 0;
  std::vector<double> mismatch;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Isometry3d Hi = robot_h(T_base_gripper[i], mode);
    for (std::size_t j = i + 1; j < n; ++j) {
      const Eigen::Isometry3d A = robot_h(T_base_gripper[j], mode).inverse() * Hi;
      const Eigen::Isometry3d B = T_cam_target[j] * T_cam_target[i].inverse();
      const Eigen::Isometry3d E = (X * B).inverse() * (A * X);
      const double et = E.translation().norm();
      const double er = rotation_angle_deg(E.linear());
      sum_t2 += et * et;
      sum_r2 += er * er;
      r.max_translation_mm = std::max(r.max_translation_mm, et);
      if (er >= r.max_rotation_deg) {
        r.max_rotation_deg = er;
        r.worst_i = static_cast<int>(i);
        r.worst_j = static_cast<int>(j);
      }
      mismatch.push_back(std::abs(rotation_angle_deg(A.linear()) - rotation_angle_deg(B.linear())));
      ++r.pairs;
    }
  }
  if (r.pairs > 0) {
    r.rms_translation_mm = std::sqrt(sum_t2 / r.pairs);
    r.rms_rotation_deg = std::sqrt(sum_r2 / r.pairs);
    const auto mid = mismatch.begin() + static_cast<std::ptrdiff_t>(mismatch.size() / 2);
    std::nth_element(mismatch.begin(), mid, mismatch.end());
    r.median_angle_mismatch_deg = *mid;
  }
  return r;
}

core::Result<HandEyeResult> calibrate_hand_eye(std::span<const Eigen::Isometry3d> T_base_gripper,
                                               std::span<const Eigen::Isometry3d> T_cam_target,
                                               const HandEyeConfig& config) {
  if (T_base_gripper.size() != T_cam_target.size()) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "%zu robot poses but %zu target poses: row i of each must be taken together",
                                       T_base_gripper.size(), T_cam_target.size()));
  }
  if (!(config.min_rotation_deg >= 0.0) || !(config.min_axis_angle_deg >= 0.0) || config.min_axis_angle_deg > 90.0) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "min_rotation_deg must be >= 0 and min_axis_angle_deg in [0, 90]"));
  }
  const std::size_t n = T_base_gripper.size();
  const std::size_t min_poses = static_cast<std::size_t>(std::max(config.min_poses, 3));
  if (n < min_poses) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%zu poses: hand-eye calibration needs at least %zu (better 10+, rotated about different axes)",
                                       n, min_poses));
  }

  // Degeneracy (Tsai-Lenz 1989, sec. IV: X is unique only with two motions whose rotation axes
  // are not parallel): the relative robot rotations must be large enough and not share one axis.
  HandEyeResult out;
  std::vector<Eigen::Vector3d> axes;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Isometry3d Hi = robot_h(T_base_gripper[i], config.mode);
    for (std::size_t j = i + 1; j < n; ++j) {
      const Eigen::AngleAxisd aa((robot_h(T_base_gripper[j], config.mode).inverse() * Hi).linear());
      const double deg = std::abs(aa.angle()) * kDeg;
      out.max_motion_rotation_deg = std::max(out.max_motion_rotation_deg, deg);
      if (deg >= config.min_rotation_deg) axes.push_back(aa.axis());
    }
  }
  if (axes.empty()) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "degenerate poses: the largest relative robot rotation is %.2f deg (need >= %.1f deg)",
                                       out.max_motion_rotation_deg, config.min_rotation_deg));
  }
  // The largest angle between two axes (an axis and its negative are the same line).
  for (std::size_t a = 0; a < axes.size(); ++a) {
    for (std::size_t b = a + 1; b < axes.size(); ++b) {
      const double c = std::min(1.0, std::abs(axes[a].dot(axes[b])));
      out.max_axis_spread_deg = std::max(out.max_axis_spread_deg, std::acos(c) * kDeg);
    }
  }
  if (out.max_axis_spread_deg < config.min_axis_angle_deg) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "degenerate poses: every robot rotation is about one axis (axes within %.2f deg, "
                                       "need %.1f): tilt the flange about a second axis",
                                       out.max_axis_spread_deg, config.min_axis_angle_deg));
  }

  std::vector<cv::Mat> R_a(n), t_a(n), R_c(n), t_c(n);
  cv::Mat R1, t1, R2, t2;
  try {
    // allocation boundary: OpenCV solvers (a tool, not a real-time path)
    if (!is_robot_world(config.method)) {
      for (std::size_t i = 0; i < n; ++i) {
        to_cv(robot_h(T_base_gripper[i], config.mode), R_a[i], t_a[i]);  // "gripper2base"
        to_cv(T_cam_target[i], R_c[i], t_c[i]);                           // "target2cam"
      }
      static constexpr cv::HandEyeCalibrationMethod kCv[] = {cv::CALIB_HAND_EYE_TSAI, cv::CALIB_HAND_EYE_PARK,
                                                             cv::CALIB_HAND_EYE_HORAUD, cv::CALIB_HAND_EYE_ANDREFF,
                                                             cv::CALIB_HAND_EYE_DANIILIDIS};
      cv::calibrateHandEye(R_a, t_a, R_c, t_c, R1, t1, kCv[static_cast<int>(config.method)]);
      auto X = from_cv(R1, t1);  // "cam2gripper": X
      if (!X) return core::fail(X.error());
      out.X = *X;
    } else {
      // c_T_w = c_T_g g_T_b b_T_w (OpenCV's naming; world = target). With H_i as above this is
      // C_i = X^-1 H_i^-1 Z, so "base2gripper" is H_i^-1, "gripper2cam" X^-1, "base2world" Z^-1.
      for (std::size_t i = 0; i < n; ++i) {
        to_cv(T_cam_target[i], R_c[i], t_c[i]);                                     // "world2cam"
        to_cv(robot_h(T_base_gripper[i], config.mode).inverse(), R_a[i], t_a[i]);  // "base2gripper"
      }
      const auto m = config.method == HandEyeMethod::shah ? cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH
                                                           : cv::CALIB_ROBOT_WORLD_HAND_EYE_LI;
      cv::calibrateRobotWorldHandEye(R_c, t_c, R_a, t_a, R1, t1, R2, t2, m);
      auto Zinv = from_cv(R1, t1);
      auto Xinv = from_cv(R2, t2);
      if (!Zinv || !Xinv) return core::fail(!Zinv ? Zinv.error() : Xinv.error());
      out.X = Xinv->inverse();
      out.Z = Zinv->inverse();
    }
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "OpenCV hand-eye solver failed: %s", e.msg.c_str()));
  }
  out.residuals = hand_eye_residuals(T_base_gripper, T_cam_target, config.mode, out.X);
  return out;
}

}  // namespace edgepose::calib
