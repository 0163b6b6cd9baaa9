// SPDX-License-Identifier: Apache-2.0
// Symmetry canonicalisation, HE.yaml, base-frame poses, Epson numbers and the PoseMsg.
#include "edgepose/est/bin_picking/block_pose_frames.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "edgepose/core/rotation.hpp"

namespace edgepose::est::binpick {

namespace {
constexpr const char* kWhere = "hand_eye_yaml";
constexpr double kPi = 3.14159265358979323846;
}  // namespace

Eigen::Matrix4d canonical_block_pose(const Eigen::Matrix4d& T, Eigen::Matrix<double, 6, 6>* covariance) noexcept {
  // U of R = Rz(U) Ry(V) Rx(W) is atan2(R10, R00) (first column = Rz(U) (cos V, 0, -sin V)).
  const double u = std::atan2(T(1, 0), T(0, 0));
  if (u > -0.5 * kPi && u <= 0.5 * kPi) return T;
  Eigen::Matrix4d out = T;
  out.block<3, 2>(0, 0) = -T.block<3, 2>(0, 0);  // T * Rz(pi): x and y columns negated
  if (covariance != nullptr) {
    // R exp(d) = (R Rz) exp(Rz^T d): the rotation perturbation's x and y flip sign, t stays.
    Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Identity();
    F(3, 3) = -1.0;
    F(4, 4) = -1.0;
    *covariance = F * *covariance * F;
  }
  return out;
}

core::Result<Eigen::Matrix4d> read_hand_eye(const char* path) {
  struct stat st {};
  if (::stat(path, &st) != 0) {
    return core::fail(core::make_sys_error(core::Errc::not_found, errno, kWhere, "%s: cannot open hand-eye file", path));
  }
  Eigen::Matrix4d T;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: not an OpenCV FileStorage file", path));
    }
    cv::Mat m;
    fs["T"] >> m;
    if (m.rows != 4 || m.cols != 4) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: `T` missing or not a 4x4 matrix", path));
    }
    m.convertTo(m, CV_64F);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T(r, c) = m.at<double>(r, c);
    }
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s", path, e.msg.c_str()));
  }
  if (!T.allFinite() || std::abs(T(3, 0)) + std::abs(T(3, 1)) + std::abs(T(3, 2)) + std::abs(T(3, 3) - 1.0) > 1e-9) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: `T` last row must be 0 0 0 1", path));
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || std::abs(R.determinant() - 1.0) > 1e-6) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: `T` rotation part is not orthonormal with det +1 (within 1e-6)", path));
  }
  return T;
}

BlockPose to_base_frame(const BlockPose& in_cam, const Eigen::Matrix4d& T_base_cam) noexcept {
  BlockPose out = in_cam;
  if (!in_cam.found) return out;
  Eigen::Matrix4d T = T_base_cam * in_cam.T_parent_block;
  // t_base = R_bc t + t_bc; the right perturbation of the rotation is unchanged.
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Identity();
  A.topLeftCorner<3, 3>() = T_base_cam.topLeftCorner<3, 3>();
  out.covariance = A * in_cam.covariance * A.transpose();
  out.T_parent_block = canonical_block_pose(T, &out.covariance);  // now base-from-block
  return out;
}

std::array<double, 6> to_xyzuvw_mm_deg(const Eigen::Matrix4d& T) noexcept {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const core::RotationValues uvw = core::to_convention(R, core::RotationConvention::intrinsic_zyx);
  const double deg = 180.0 / kPi;
  return {T(0, 3) * 1e3, T(1, 3) * 1e3, T(2, 3) * 1e3, uvw[0] * deg, uvw[1] * deg, uvw[2] * deg};
}

core::PoseMsg to_pose_msg(const BlockPose& pose, const core::FrameName& parent, std::uint64_t sequence,
                          std::int64_t t_capture_ns) noexcept {
  core::PoseMsg msg;
  msg.parent = parent;
  msg.child = "block";
  msg.sequence = sequence;
  msg.t_capture_ns = t_capture_ns;
  if (!pose.found) {
    msg.status = core::PoseStatus::no_target;
    return msg;  // identity pose, NaN covariance, quality 0: nothing to act on
  }
  msg.status = pose.status;
  msg.T_parent_child.matrix() = pose.T_parent_block;
  msg.covariance = pose.covariance;
  msg.quality = pose.quality;
  return msg;
}

}  // namespace edgepose::est::binpick
