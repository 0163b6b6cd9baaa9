// SPDX-License-Identifier: Apache-2.0
// The model-based block pose: top-face corners -> IPPE (both solutions) -> choice -> LM -> covariance.
#include "edgepose/est/bin_picking/block_pose.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/bin_picking/block_pose_frames.hpp"
#include "edgepose/est/planar_target/planar_pose.hpp"

namespace edgepose::est::binpick {

namespace {
constexpr const char* kWhere = "block_pose";
constexpr double kDegPerRad = 57.29577951308232;

struct Candidate {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  double err = INFINITY;
  double tilt_deg = 180.0;
  bool plausible = false;
};

// A top-face pose is plausible when the face is seen from its front (normal towards the camera)
// and its normal is within max_tilt_deg of the floor's up direction (a block lying on the floor).
void judge(Candidate& c, const BlockPoseConfig& cfg) {
  const Eigen::Vector3d n = c.T.block<3, 1>(0, 2);
  const Eigen::Vector3d t = c.T.block<3, 1>(0, 3);
  const double cosang = std::clamp(n.dot(cfg.floor_up_cam.normalized()), -1.0, 1.0);
  c.tilt_deg = std::acos(cosang) * kDegPerRad;
  c.plausible = n.dot(-t) > 0.0 && c.tilt_deg <= cfg.max_tilt_deg;
}
}  // namespace

const char* to_string(BlockMiss miss) noexcept {
  switch (miss) {
    case BlockMiss::none: return "none";
    case BlockMiss::no_blob: return "no_blob";
    case BlockMiss::no_edges: return "no_edges";
    case BlockMiss::implausible: return "implausible";
    case BlockMiss::reprojection: return "reprojection";
  }
  return "unknown";
}

BlockPoseEstimator::BlockPoseEstimator(const BlockPoseConfig& config, const planar_target::CameraIntrinsics& camera)
    : config_(config), camera_(camera), edges_(config.edges, camera.width, camera.height) {
  camera_.distortion = camera.distortion.clone();
  grey_.create(camera_.height, camera_.width, CV_8UC1);
  const auto hl = static_cast<float>(0.5 * config_.block.length_m);
  const auto hw = static_cast<float>(0.5 * config_.block.width_m);
  // TopFace's order (long side first, negative signed area in the image) is this order for a
  // face-up block: x along the first side, then +y (checked by the unit tests' projections).
  object_m_ = {{-hl, -hw, 0.0f}, {hl, -hw, 0.0f}, {hl, hw, 0.0f}, {-hl, hw, 0.0f}};
  image_px_.resize(4);
  projected_px_.resize(4);
  const auto h = static_cast<float>(config_.block.height_m);  // bottom face, in the top face's frame
  box_m_ = object_m_;
  for (const auto& p : object_m_) box_m_.emplace_back(p.x, p.y, -h);
  box_px_.resize(8);
}

void BlockPoseEstimator::project_top_face(const Eigen::Matrix4d& T, std::array<Eigen::Vector2d, 4>& corners,
                                          std::array<double, 4>& side_face_px) noexcept {
  side_face_px.fill(0.0);
  try {
    cv::Matx33d R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = T(r, c);
    }
    cv::Matx31d rvec;
    cv::Rodrigues(R, rvec);
    const cv::Matx31d tvec(T(0, 3), T(1, 3), T(2, 3));
    // allocation boundary: projectPoints allocates its Jacobian scratch inside OpenCV.
    cv::projectPoints(box_m_, rvec, tvec, cv::Mat(camera_.K), camera_.distortion, box_px_);
  } catch (const cv::Exception&) {
    return;  // keep the corners given: refine() then searches around the previous estimate
  }
  for (std::size_t i = 0; i < 4; ++i) corners[i] = Eigen::Vector2d(box_px_[i].x, box_px_[i].y);
  // Side k runs from corner k to k+1; its face is seen when the camera centre (top-face frame)
  // lies on the outer side of its plane. Outward normals: -y, +x, +y, -x (object_m_'s order).
  const Eigen::Vector3d C = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  const std::array<Eigen::Vector2d, 4> normal_xy = {Eigen::Vector2d(0, -1), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                                    Eigen::Vector2d(-1, 0)};
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& c : corners) centre += 0.25 * c;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t k1 = (k + 1) % 4;
    const Eigen::Vector2d mid_obj(0.5 * (object_m_[k].x + object_m_[k1].x), 0.5 * (object_m_[k].y + object_m_[k1].y));
    if (normal_xy[k].dot(C.head<2>() - mid_obj) <= 0.0) continue;
    const Eigen::Vector2d a = corners[k], b = corners[k1];
    const Eigen::Vector2d d = (b - a).normalized();
    Eigen::Vector2d n(-d.y(), d.x());
    if (n.dot(0.5 * (a + b) - centre) < 0.0) n = -n;
    const Eigen::Vector2d bottom_mid(0.5 * (box_px_[k + 4].x + box_px_[k1 + 4].x), 0.5 * (box_px_[k + 4].y + box_px_[k1 + 4].y));
    side_face_px[k] = std::max(0.0, n.dot(bottom_mid - 0.5 * (a + b)));
  }
}

// Gauss-Newton on the top-face pose T = (R, t) (right perturbation, PoseMsg's [t, delta]):
// the corners' reprojection residuals over sigma_c, plus, when tilt_prior_sigma_deg > 0, the
// floor prior: the top face's normal R e_z equals floor_up_cam, as the two first components of
// v = R^T up (zero when aligned) over sin(sigma). A MAP estimate; without the prior, plain
// least squares. Returns the cost; J^T J (information) in `info`.
double BlockPoseEstimator::refine_pose(const std::array<Eigen::Vector2d, 4>& corners, double sigma_c,
                                       Eigen::Matrix4d& T, Eigen::Matrix<double, 6, 6>& info, double& rms_px) const noexcept {
  const double fx = camera_.K(0, 0), fy = camera_.K(1, 1), cx = camera_.K(0, 2), cy = camera_.K(1, 2);
  const Eigen::Vector3d up = config_.floor_up_cam.normalized();
  const double prior_w = config_.tilt_prior_sigma_deg > 0.0 ? 1.0 / std::sin(config_.tilt_prior_sigma_deg / kDegPerRad) : 0.0;
  double cost = 0.0;
  for (int iter = 0; iter < 12; ++iter) {
    Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = T.topRightCorner<3, 1>();
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    cost = 0.0;
    double sse_px = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      const Eigen::Vector3d X(object_m_[i].x, object_m_[i].y, 0.0);
      const Eigen::Vector3d p = R * X + t;
      const Eigen::Vector2d r((fx * p.x() / p.z() + cx - corners[i].x()), (fy * p.y() / p.z() + cy - corners[i].y()));
      sse_px += r.squaredNorm();
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << fx / p.z(), 0.0, -fx * p.x() / (p.z() * p.z()), 0.0, fy / p.z(), -fy * p.y() / (p.z() * p.z());
      Eigen::Matrix3d Xx;
      Xx << 0.0, -X.z(), X.y(), X.z(), 0.0, -X.x(), -X.y(), X.x(), 0.0;
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols<3>() = Jp / sigma_c;
      J.rightCols<3>() = -Jp * R * Xx / sigma_c;
      const Eigen::Vector2d rw = r / sigma_c;
      H.noalias() += J.transpose() * J;
      g.noalias() += J.transpose() * rw;
      cost += rw.squaredNorm();
    }
    if (prior_w > 0.0) {
      const Eigen::Vector3d v = R.transpose() * up;  // (R exp d)^T up = (I - [d]x) v = v + [v]x d
      Eigen::Matrix3d vx;
      vx << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
      Eigen::Matrix<double, 2, 6> J = Eigen::Matrix<double, 2, 6>::Zero();
      J.rightCols<3>() = prior_w * vx.topRows<2>();
      const Eigen::Vector2d rw = prior_w * v.head<2>();
      H.noalias() += J.transpose() * J;
      g.noalias() += J.transpose() * rw;
      cost += rw.squaredNorm();
    }
    info = H;
    rms_px = std::sqrt(sse_px / 4.0);
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity());
    const Eigen::Matrix<double, 6, 1> step = -ldlt.solve(g);
    if (!step.allFinite()) break;
    T.topRightCorner<3, 1>() += step.head<3>();
    const Eigen::Vector3d d = step.tail<3>();
    if (d.norm() > 0.0) R = R * Eigen::AngleAxisd(d.norm(), d.normalized()).toRotationMatrix();
    T.topLeftCorner<3, 3>() = R;
    if (step.head<3>().norm() < 1e-9 && d.norm() < 1e-9) break;
  }
  return cost;
}

core::Result<bool> BlockPoseEstimator::solve(const TopFace& face, BlockPose& out) noexcept {
  for (std::size_t i = 0; i < 4; ++i) {
    image_px_[i] = cv::Point2f(static_cast<float>(face.corners_px[i].x()), static_cast<float>(face.corners_px[i].y()));
  }
  // allocation boundary: solve_planar_pose runs OpenCV's IPPE and LM (planar_pose.hpp).
  auto solved = planar_target::solve_planar_pose(object_m_, image_px_, camera_);
  if (!solved) return core::fail(solved.error());
  // The corners in an ideal pinhole image (the line intersections were found in the distorted one).
  std::array<Eigen::Vector2d, 4> ideal = face.corners_px;
  if (cv::countNonZero(camera_.distortion) > 0) {
    try {
      // allocation boundary: undistortPoints allocates inside OpenCV.
      cv::undistortPoints(image_px_, projected_px_, cv::Mat(camera_.K), camera_.distortion, cv::noArray(), cv::Mat(camera_.K));
      for (std::size_t i = 0; i < 4; ++i) ideal[i] = Eigen::Vector2d(projected_px_[i].x, projected_px_[i].y);
    } catch (const cv::Exception& e) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "OpenCV: %s", e.msg.c_str()));
    }
  }
  // Corner noise from the line fits: a TLS line through m points with residual sigma has, at
  // its ends, variance 4 sigma^2 / m; a corner takes the mean over the four lines.
  double corner_var = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    corner_var += 0.25 * 4.0 * face.line_sigma_px[k] * face.line_sigma_px[k] / std::max(1, face.line_points[k]);
  }
  const double sigma_c = std::sqrt(std::max(corner_var, config_.min_corner_sigma_px * config_.min_corner_sigma_px));
  std::array<Candidate, 2> c;
  std::array<double, 2> cost = {INFINITY, INFINITY};
  std::array<Eigen::Matrix<double, 6, 6>, 2> info;
  const int n_cand = std::isfinite(solved->other_reproj_px) ? 2 : 1;
  for (int k = 0; k < n_cand; ++k) {
    const auto i = static_cast<std::size_t>(k);
    c[i].T = k == 0 ? solved->T_cam_target : solved->T_cam_target_other;
    cost[i] = refine_pose(ideal, sigma_c, c[i].T, info[i], c[i].err);
    judge(c[i], config_);
  }
  // IPPE's planar ambiguity (Collins & Bartoli 2014, sec. 6): both starts are refined; the lower
  // MAP cost wins among the plausible ones (facing the camera, within max_tilt_deg). Without the
  // prior term, two fits within ambiguity_ratio are decided by the smaller tilt.
  std::size_t pick = 2;
  for (std::size_t k = 0; k < 2; ++k) {
    if (c[k].plausible && (pick == 2 || cost[k] < cost[pick])) pick = k;
  }
  if (config_.tilt_prior_sigma_deg <= 0.0 && c[0].plausible && c[1].plausible &&
      std::max(c[0].err, c[1].err) < config_.ambiguity_ratio * std::max(std::min(c[0].err, c[1].err), 1e-3)) {
    pick = c[1].tilt_deg < c[0].tilt_deg ? 1 : 0;
  }
  if (pick == 2) {
    out.miss = BlockMiss::implausible;
    out.reproj_px = c[0].err;
    out.other_reproj_px = c[1].err;
    out.tilt_deg = c[0].tilt_deg;
    return false;
  }
  const Candidate& chosen = c[pick];
  const Candidate& other = c[1 - pick];
  out.reproj_px = chosen.err;
  out.other_reproj_px = other.err;
  out.tilt_deg = chosen.tilt_deg;
  // The prior decided when the other solution fits the corners about as well.
  out.chosen_by_prior = other.plausible && other.err < config_.ambiguity_ratio * std::max(chosen.err, 1e-3);
  if (chosen.err > config_.max_reproj_px) {
    out.miss = BlockMiss::reprojection;
    return false;
  }
  T_cam_top_ = chosen.T;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(info[pick]);
  const Eigen::Matrix<double, 6, 6> cov = ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  // From the top face's frame to the block's (origin h = height / 2 below, at the centre):
  // t_b = t - h R e_z, so d t_b = d t + h R [e_z]x d delta (right perturbation), the rotation
  // perturbation unchanged.
  const double h = 0.5 * config_.block.height_m;
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift(2, 3) = -h;
  out.T_parent_block = T_cam_top_ * shift;
  Eigen::Matrix3d ez_x;
  ez_x << 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  J.topRightCorner<3, 3>() = h * T_cam_top_.topLeftCorner<3, 3>() * ez_x;
  out.covariance = J * cov * J.transpose();
  out.corners_px = face.corners_px;
  return true;
}

core::Result<BlockPose> BlockPoseEstimator::locate(const cv::Mat& image) noexcept {
  ++stats_.frames;
  if ((image.type() != CV_8UC1 && image.type() != CV_8UC3) || image.cols != camera_.width || image.rows != camera_.height) {
    ++stats_.rejected_inputs;
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "image is %dx%d (type %d), the camera file says %dx%d mono8 or bgr8", image.cols,
                                       image.rows, image.type(), camera_.width, camera_.height));
  }
  const cv::Mat* grey = &image;
  if (image.type() == CV_8UC3) {
    try {
      cv::cvtColor(image, grey_, cv::COLOR_BGR2GRAY);  // into the preallocated plane: no allocation
    } catch (const cv::Exception& e) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "OpenCV: %s", e.msg.c_str()));
    }
    grey = &grey_;
  }
  BlockPose out;
  TopFace face;
  auto seg = edges_.segment(*grey, face);
  if (!seg) return core::fail(seg.error());
  out.candidates = face.candidates;
  auto finish_miss = [&](BlockMiss miss) {
    out.found = false;
    out.miss = miss;
    out.status = core::PoseStatus::no_target;
    out.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
    ++stats_.misses;
    return out;
  };
  if (!*seg) return finish_miss(BlockMiss::no_blob);
  std::array<Eigen::Vector2d, 4> approx = face.corners_px;
  if (!edges_.refine(*grey, approx, 0.0, face)) return finish_miss(BlockMiss::no_edges);
  auto ok = solve(face, out);
  if (!ok) return core::fail(ok.error());
  if (!*ok) return finish_miss(out.miss);
  // The wide pass takes the first edge met from the inside; re-search narrowly around the top
  // face projected from the pose, which also straightens sides that caught a neighbouring edge.
  for (int pass = 0; pass < config_.refine_passes; ++pass) {
    std::array<double, 4> side_face_px{};
    project_top_face(T_cam_top_, approx, side_face_px);
    TopFace narrow = face;
    if (!edges_.refine(*grey, approx, config_.edges.refine_window_px, narrow, &side_face_px)) break;
    BlockPose trial = out;
    auto again = solve(narrow, trial);
    if (!again) return core::fail(again.error());
    if (!*again) break;  // keep the previous pose (solve() only sets T_cam_top_ on success)
    out = trial;
    face = narrow;
  }
  out.T_parent_block = canonical_block_pose(out.T_parent_block, &out.covariance);
  out.found = true;
  out.miss = BlockMiss::none;
  out.status = core::PoseStatus::ok;
  out.quality = static_cast<float>(std::clamp(1.0 - out.reproj_px / config_.max_reproj_px, 0.0, 1.0));
  if (out.chosen_by_prior) {
    out.quality *= 0.5f;
    ++stats_.chosen_by_prior;
  }
  ++stats_.found;
  return out;
}

}  // namespace edgepose::est::binpick
