// SPDX-License-Identifier: Apache-2.0
// IPPE + LM + covariance for a planar target (OpenCV calib3d; exceptions stop here).
#include "edgepose/est/planar_target/planar_pose.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <opencv2/calib3d.hpp>

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "planar_pose";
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
    // The planar ambiguity: keep the solution with the smaller reprojection error
    // (solvePnPGeneric sorts them, but we choose explicitly) and in front of the camera.
    int best = -1;
    double best_err = INFINITY;
    double other_err = INFINITY;
    for (int s = 0; s < solutions; ++s) {
      rvecs[static_cast<std::size_t>(s)].convertTo(rvecs[static_cast<std::size_t>(s)], CV_64F);
      tvecs[static_cast<std::size_t>(s)].convertTo(tvecs[static_cast<std::size_t>(s)], CV_64F);
      const double e = errs.at<double>(s);
      const double z = tvecs[static_cast<std::size_t>(s)].at<double>(2);
      if (z <= 0.0) continue;
      if (e < best_err) {
        other_err = best_err;
        best_err = e;
        best = s;
      } else if (e < other_err) {
        other_err = e;
      }
    }
    if (best < 0) return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "no IPPE pose in front of the camera"));
    cv::Mat rvec = rvecs[static_cast<std::size_t>(best)].clone();
    cv::Mat tvec = tvecs[static_cast<std::size_t>(best)].clone();
    cv::solvePnPRefineLM(object_m, image_px, K, camera.distortion, rvec, tvec,
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-10));
    std::vector<cv::Point2f> projected;
    cv::Mat J;  // 2n x (3 rot + 3 trans + 4 focal/centre + distortion)
    cv::projectPoints(object_m, rvec, tvec, K, camera.distortion, projected, J);
    double sse = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const cv::Point2f d = projected[i] - image_px[i];
      sse += static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y;
    }
    out.reproj_px = std::sqrt(sse / static_cast<double>(n));
    out.other_reproj_px = std::isfinite(other_err) ? other_err : INFINITY;
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    for (int r = 0; r < J.rows; ++r) {
      Eigen::Matrix<double, 6, 1> row;
      for (int c = 0; c < 6; ++c) row[c] = J.at<double>(r, c);
      JtJ.noalias() += row * row.transpose();
    }
    const double dof = static_cast<double>(2 * n) - 6.0;
    const double sigma2 = dof > 0.0 ? sse / dof : INFINITY;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(JtJ);
    out.covariance = sigma2 * ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out.T_cam_target(r, c) = R(r, c);
      out.T_cam_target(r, 3) = tvec.at<double>(r);
    }
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "OpenCV: %s", e.msg.c_str()));
  }
  return out;
}

}  // namespace edgepose::est::planar_target
