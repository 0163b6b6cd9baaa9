// SPDX-License-Identifier: Apache-2.0
// HE.yaml on cv::FileStorage; OpenCV exceptions become Errors here.
#include "edgepose/calibrate/hand_eye_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <opencv2/core.hpp>
#include <string>

#include "calibration_file.hpp"

namespace edgepose::calib {

namespace {

constexpr const char* kWhere = "hand_eye_yaml";

cv::Mat to_mat_m(const Eigen::Isometry3d& T_mm) {
  cv::Mat M = cv::Mat::eye(4, 4, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M.at<double>(r, c) = T_mm.linear()(r, c);
    M.at<double>(r, 3) = T_mm.translation()(r) / 1000.0;
  }
  return M;
}

}  // namespace

core::Status write_hand_eye(const char* path, const HandEyeResult& result, const HandEyeConfig& config, int poses,
                            const PoseCsvFormat& csv_format) {
  const bool in_hand = config.mode == HandEyeMode::eye_in_hand;
  try {
    cv::FileStorage fs;
    if (auto opened = open_calibration_file(path, kWhere, fs); !opened) return opened;
    fs << "mode" << std::string(to_string(config.mode));
    fs << "method" << std::string(to_string(config.method));
    fs << "T_name" << (in_hand ? "T_gripper_cam" : "T_base_cam");
    fs << "T" << to_mat_m(result.X);
    if (is_robot_world(config.method)) {
      fs << "Z_name" << (in_hand ? "T_base_target" : "T_gripper_target");
      fs << "Z" << to_mat_m(result.Z);
    }
    fs << "translation_unit" << "m";
    fs << "poses" << poses;
    fs << "rotation_convention" << std::string(core::to_string(csv_format.rotation));
    fs << "angles" << (csv_format.degrees ? "deg" : "rad");
    const HandEyeResiduals& r = result.residuals;
    fs << "residual_pairs" << r.pairs;
    fs << "rms_translation_mm" << r.rms_translation_mm;
    fs << "max_translation_mm" << r.max_translation_mm;
    fs << "rms_rotation_deg" << r.rms_rotation_deg;
    fs << "max_rotation_deg" << r.max_rotation_deg;
    fs << "median_angle_mismatch_deg" << r.median_angle_mismatch_deg;
    fs << "max_motion_rotation_deg" << result.max_motion_rotation_deg;
    fs << "max_axis_spread_deg" << result.max_axis_spread_deg;
    fs.release();
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::io_error, kWhere, "%s: %s", path, e.msg.c_str()));
  }
  return {};
}

core::Result<HandEyeTransform> read_hand_eye(const char* path) {
  struct stat st {};
  if (::stat(path, &st) != 0) {
    return core::fail(core::make_sys_error(core::Errc::not_found, errno, kWhere, "%s: cannot open hand-eye file", path));
  }
  auto corrupt = [path](const char* what) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s", path, what));
  };
  HandEyeTransform out;
  cv::Mat M;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) return corrupt("not an OpenCV FileStorage file (YAML/XML/JSON)");
    const cv::FileNode mode_node = fs["mode"];
    if (mode_node.empty() || !mode_node.isString()) return corrupt("mode missing (eye-in-hand or eye-to-hand)");
    const auto mode = parse_hand_eye_mode(static_cast<std::string>(mode_node));
    if (!mode) return corrupt("mode must be eye-in-hand or eye-to-hand");
    out.mode = *mode;
    const cv::FileNode t_node = fs["T"];
    if (t_node.empty()) return corrupt("T missing (4x4, metres)");
    t_node >> M;
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s", path, e.msg.c_str()));
  }
  if (M.rows != 4 || M.cols != 4 || M.channels() != 1) {
    char what[64];
    std::snprintf(what, sizeof what, "T is %dx%d, expected 4x4", M.rows, M.cols);
    return corrupt(what);
  }
  M.convertTo(M, CV_64F);
  if (!cv::checkRange(M)) return corrupt("T has a non-finite value");
  Eigen::Matrix4d E;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) E(r, c) = M.at<double>(r, c);
  }
  if (E.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) return corrupt("T's bottom row must be 0 0 0 1");
  const Eigen::Matrix3d R = E.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0) {
    return corrupt("T's rotation is not orthonormal with det +1");
  }
  out.T.matrix() = E;
  return out;
}

}  // namespace edgepose::calib
