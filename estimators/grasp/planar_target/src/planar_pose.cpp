// SPDX-License-Identifier: Apache-2.0
// IPPE + LM + covariance for a planar target (OpenCV calib3d; exceptions stop here).
#include "edgepose/est/planar_target/planar_pose.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <opencv2/calib3d.hpp>

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "planar_pose";
constexpr double kSamePoseRad = 1.0 * 3.14159265358979 / 180.0;  ///< refined solutions closer: one pose
}

core::Result<PlanarPoseResult> solve_planar_pose(const std::vector<cv::Point3f>& object_m,
                                                 const std::vector<cv::Point2f>& image_px,
                                                 const CameraIntrinsics& camera) noexcept {
  const std::size_t n = object_m.size();
  if (n < 4 || n != image_px.size()) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "need >= 4 matching points, got %zu/%zu",
                                       n, image_px.size()));
  }
  PlanarPoseResult out;
  try {
    // allocation boundary: OpenCV's solvers allocate their own scratch and outputs.
    std::vector<cv::Mat> rvecs;
    std::vector<cv::Mat> tvecs;
    cv::Mat errs(1, 1, CV_64F);  // non-empty: solvePnPGeneric keeps its type (double)
    const cv::Mat K(camera.K);
    const int solutions = cv::solvePnPGeneric(object_m, image_px, K, camera.distortion, rvecs, tvecs, false,
                                              cv::SOLVEPNP_IPPE, cv::noArray(), cv::noArray(), errs);
    if (solutions < 1) return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "IPPE found no pose"));
    // The planar ambiguity: refine each IPPE solution in front of the camera with LM and keep
    // the one with the smaller RMS reprojection error; the other's error, in the same metric,
    // says how clearly the data chose (IPPE, Collins & Bartoli 2014, sec. 6).
    std::vector<cv::Point2f> projected;
    auto rms_of = [&](const cv::Mat& rv, const cv::Mat& tv) {
      cv::projectPoints(object_m, rv, tv, K, camera.distortion, projected);
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const cv::Point2f d = projected[i] - image_px[i];
        sum += static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y;
      }
      return std::sqrt(sum / static_cast<double>(n));
    };
    cv::Mat rvec, tvec, other_rvec, other_tvec;
    double best_err = INFINITY;
    double other_err = INFINITY;
    for (int s = 0; s < solutions; ++s) {
      cv::Mat rv, tv;
      rvecs[static_cast<std::size_t>(s)].convertTo(rv, CV_64F);
      tvecs[static_cast<std::size_t>(s)].convertTo(tv, CV_64F);
      if (tv.at<double>(2) <= 0.0) continue;
      cv::solvePnPRefineLM(object_m, image_px, K, camera.distortion, rv, tv,
                           cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-10));
      const double e = rms_of(rv, tv);
      if (!rvec.empty()) {
        // LM often pulls both starts into the same minimum: then there is no ambiguity.
        cv::Matx33d Ra, Rb;
        cv::Rodrigues(rv, Ra);
        cv::Rodrigues(rvec, Rb);
        const cv::Matx33d dR = Ra.t() * Rb;
        const double c = std::clamp((dR(0, 0) + dR(1, 1) + dR(2, 2) - 1.0) * 0.5, -1.0, 1.0);
        if (std::acos(c) < kSamePoseRad) {
          if (e < best_err) {
            best_err = e;
            rvec = rv;
            tvec = tv;
          }
          continue;
        }
      }
      if (e < best_err) {
        other_err = best_err;
        other_rvec = rvec;
        other_tvec = tvec;
        best_err = e;
        rvec = rv;
        tvec = tv;
      } else if (e < other_err) {
        other_err = e;
        other_rvec = rv;
        other_tvec = tv;
      }
    }
    (void)errs;
    if (rvec.empty()) return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "no IPPE pose in front of the camera"));
    const double sse = best_err * best_err * static_cast<double>(n);
    out.reproj_px = best_err;
    out.other_reproj_px = other_err;
    cv::Matx33d Rcv;
    cv::Rodrigues(rvec, Rcv);
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = Rcv(r, c);
    }
    const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    // Gauss-Newton normal matrix in PoseMsg's parameters [t, delta] with T = (R exp(delta), t):
    // d p_cam / d t = I, d p_cam / d delta = -R [X]x; pinhole projection Jacobian (distortion's
    // own Jacobian neglected: a small correction for the lenses this targets).
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    const double fx = camera.K(0, 0), fy = camera.K(1, 1);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d X(object_m[i].x, object_m[i].y, object_m[i].z);
      const Eigen::Vector3d p = R * X + t;
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << fx / p.z(), 0.0, -fx * p.x() / (p.z() * p.z()), 0.0, fy / p.z(), -fy * p.y() / (p.z() * p.z());
      Eigen::Matrix3d Xx;
      Xx << 0.0, -X.z(), X.y(), X.z(), 0.0, -X.x(), -X.y(), X.x(), 0.0;
      Eigen::Matrix<double, 2, 6> Ji;
      Ji.leftCols<3>() = Jp;
      Ji.rightCols<3>() = -Jp * R * Xx;
      JtJ.noalias() += Ji.transpose() * Ji;
    }
    const double dof = static_cast<double>(2 * n) - 6.0;
    const double sigma2 = dof > 0.0 ? sse / dof : INFINITY;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(JtJ);
    out.covariance = sigma2 * ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
    out.T_cam_target.topLeftCorner<3, 3>() = R;
    out.T_cam_target.topRightCorner<3, 1>() = t;
    if (std::isfinite(other_err) && !other_rvec.empty()) {
      cv::Matx33d Ro;
      cv::Rodrigues(other_rvec, Ro);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out.T_cam_target_other(r, c) = Ro(r, c);
        out.T_cam_target_other(r, 3) = other_tvec.at<double>(r);
      }
    }
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "OpenCV: %s", e.msg.c_str()));
  }
  return out;
}

}  // namespace edgepose::est::planar_target
