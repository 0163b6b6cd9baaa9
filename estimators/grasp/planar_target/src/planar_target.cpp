// SPDX-License-Identifier: Apache-2.0
// The planar target pipeline: preprocess, detect, describe, match, homography, pose, tracking.
#include "edgepose/est/planar_target/planar_target.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/planar_pose.hpp"

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "planar_target";

cv::Point2f apply(const cv::Matx33d& H, cv::Point2f p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2])};
}
}  // namespace

PlanarTargetLocator::PlanarTargetLocator(const Config& config, const Capacity& capacity)
    : config_(config),
      capacity_(capacity),
      fast_hessian_([&] {
        FastHessianConfig fh = config.fast_hessian;
        fh.max_keypoints = std::min(fh.max_keypoints, capacity.max_keypoints);
        return fh;
      }(), capacity.max_width, capacity.max_height),
      matcher_(static_cast<std::size_t>(capacity.max_keypoints)),
      dense_(config.dense, capacity.max_width, capacity.max_height) {
  // rBRIEF (Rublee et al. 2011): OpenCV's ORB describes our keypoints at their `octave` level
  // with their `angle`; for Detector::orb it also detects.
  const int features = config_.detector == Detector::orb ? std::min(config_.orb_features, capacity.max_keypoints)
                                                           : capacity.max_keypoints;
  orb_ = cv::ORB::create(features, config_.fast_hessian.orb_scale_factor, config_.fast_hessian.orb_levels);
  const auto n_image = static_cast<std::size_t>(capacity.max_keypoints) * kMaxChannels;
  const auto n = static_cast<std::size_t>(template_rows());  // template side
  for (cv::Mat& c : channel_buf_) c.create(capacity.max_height, capacity.max_width, CV_8UC1);
  if (config_.preprocess.deblur == Deblur::richardson_lucy) {
    deblur_ = std::make_unique<GaussianDeblur>(config_.preprocess.deblur_params, capacity.max_width, capacity.max_height);
    for (cv::Mat& c : deblur_buf_) c.create(capacity.max_height, capacity.max_width, CV_8UC1);
  } else if (config_.preprocess.deblur == Deblur::wiener) {
    wiener_ = std::make_unique<WienerDeblur>(config_.preprocess.wiener_params, config_.preprocess.deblur_params,
                                             capacity.max_width, capacity.max_height);
    for (cv::Mat& c : deblur_buf_) c.create(capacity.max_height, capacity.max_width, CV_8UC1);
  }
  if (config_.fine_upsample) {
    const int side = 2 * (config_.fine_max_px + 2 * config_.fine_margin_px) + 4;
    for (cv::Mat& c : fine_buf_) c.create(side, side, CV_8UC1);
  }
  image_points_.reserve(n_image);
  scratch_points_.reserve(static_cast<std::size_t>(capacity.max_keypoints));
  image_storage_.create(static_cast<int>(n_image), 32, CV_8UC1);
  template_storage_.create(static_cast<int>(n), 32, CV_8UC1);
  matches_.reserve(n);
  scratch_matches_.reserve(n);
  predicted_.reserve(n);
  src_.reserve(n);
  dst_.reserve(n);
  match_of_src_.reserve(n);
  mask_.reserve(n);
  object_m_.reserve(n);
  image_px_.reserve(n);
  const auto grid = static_cast<std::size_t>(std::max(2, config_.dense_grid));
  grid_m_.reserve(grid * grid);
  grid_px_.reserve(grid * grid);
  template_points_.reserve(n);
  template_tilted_.reserve(n);
}

core::Status PlanarTargetLocator::prepare(const cv::Mat& image, bool rgb) noexcept {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "expected an 8-bit grey or BGR image"));
  }
  if (image.cols > capacity_.max_width || image.rows > capacity_.max_height) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "image %dx%d exceeds capacity %dx%d",
                                       image.cols, image.rows, capacity_.max_width, capacity_.max_height));
  }
  // Continuous headers over the preallocated buffers (not ROI views: OpenCV's borders must not
  // reach into stale pixels of an earlier, larger image). Nothing is allocated.
  for (int c = 0; c < kMaxChannels; ++c) {
    channels_[static_cast<std::size_t>(c)] =
        cv::Mat(image.rows, image.cols, CV_8UC1, channel_buf_[static_cast<std::size_t>(c)].data);
  }
  // Preprocessing plug-in point: deblurring goes here (configure rejects it until it is built).
  if (image.channels() == 1) {
    n_channels_ = 1;
    if (image.data != channels_[0].data) image.copyTo(channels_[0]);
    return {};
  }
  if (config_.preprocess.colour == ColourModel::grey) {
    n_channels_ = 1;
    try {
      cv::cvtColor(image, channels_[0], rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
    } catch (const cv::Exception& e) {
      return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "OpenCV: %s", e.msg.c_str()));
    }
    return {};
  }
  // Gaussian colour model (Geusebroek et al., "Color invariance", IEEE PAMI 23(12), 2001):
  // E = 0.06 R + 0.63 G + 0.27 B, E_lambda = 0.30 R + 0.04 G - 0.35 B. Channel 0 is E, channel 1
  // the intensity-normalised yellow-blue invariant C_lambda = E_lambda / E (sec. 5), so that
  // regions of equal grey but different colour keep an edge between them.
  n_channels_ = 2;
  const int r_at = rgb ? 0 : 2;
  const int b_at = rgb ? 2 : 0;
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* px = image.ptr<std::uint8_t>(y);
    std::uint8_t* e_out = channels_[0].ptr<std::uint8_t>(y);
    std::uint8_t* c_out = channels_[1].ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x, px += 3) {
      const float R = px[r_at], G = px[1], B = px[b_at];
      const float E = 0.06f * R + 0.63f * G + 0.27f * B;
      const float El = 0.30f * R + 0.04f * G - 0.35f * B;
      e_out[x] = cv::saturate_cast<std::uint8_t>(E * (1.0f / 0.96f));
      c_out[x] = cv::saturate_cast<std::uint8_t>(128.0f + kChromaGain * El / (E + kChromaFloor));
    }
  }
  return {};
}

// Keypoints and descriptors of every prepared channel inside `window`, concatenated; each
// keypoint's class_id is its channel, `ranges[c]` its rows in `storage`.
core::Status PlanarTargetLocator::detect_describe(const cv::Rect& window, std::vector<cv::KeyPoint>& points,
                                                  cv::Mat& storage, cv::Mat& descriptors,
                                                  std::array<cv::Range, kMaxChannels>& ranges) noexcept {
  points.clear();
  int total = 0;
  blur_sigma_px_ = 0.0f;
  kernel_ = BlurKernel{};
  deblurred_ = false;
  const cv::Point2f offset(static_cast<float>(window.x), static_cast<float>(window.y));
  for (int c = 0; c < kMaxChannels; ++c) {
    ranges[static_cast<std::size_t>(c)] = cv::Range(total, total);
    if (c >= n_channels_) continue;
    cv::Mat sub = channels_[static_cast<std::size_t>(c)](window);
    if (learning_template_) {
      // The template is the sharp reference (its tilted views are blurred on purpose): as is.
    } else if (deblur_) {
      // The blur is a property of the optics: estimate it on the intensity channel, apply to all.
      if (c == 0) blur_sigma_px_ = deblur_->estimate_sigma(sub);
      if (blur_sigma_px_ >= deblur_->config().min_sigma_px) {
        cv::Mat out(window.height, window.width, CV_8UC1, deblur_buf_[static_cast<std::size_t>(c)].data);
        EDGEPOSE_TRY(deblur_->deconvolve(sub, blur_sigma_px_, out));
        sub = out;
        deblurred_ = true;
      }
    } else if (wiener_) {
      if (c == 0) {
        kernel_ = wiener_->estimate(sub);
        blur_sigma_px_ = kernel_.sigma_px;
      }
      if (kernel_.kind != BlurKernel::Kind::none) {
        cv::Mat out(window.height, window.width, CV_8UC1, deblur_buf_[static_cast<std::size_t>(c)].data);
        EDGEPOSE_TRY(wiener_->deconvolve(sub, kernel_, out));
        sub = out;
        deblurred_ = true;
      }
    }
    try {
      // allocation boundary: ORB's pyramid, its keypoint filtering and the descriptor Mat.
      if (config_.detector == Detector::fast_hessian) {
        EDGEPOSE_TRY(fast_hessian_.detect(sub, scratch_points_));
        orb_->compute(sub, scratch_points_, scratch_descriptors_);
      } else {
        orb_->detectAndCompute(sub, cv::noArray(), scratch_points_, scratch_descriptors_);
      }
    } catch (const cv::Exception& e) {
      return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "OpenCV: %s", e.msg.c_str()));
    }
    if (scratch_descriptors_.rows != static_cast<int>(scratch_points_.size())) continue;
    const int k = std::min(scratch_descriptors_.rows, storage.rows - total);
    if (k <= 0) continue;
    scratch_descriptors_.rowRange(0, k).copyTo(storage.rowRange(total, total + k));
    for (int i = 0; i < k; ++i) {
      cv::KeyPoint kp = scratch_points_[static_cast<std::size_t>(i)];
      kp.pt += offset;
      kp.class_id = c;
      points.push_back(kp);
    }
    ranges[static_cast<std::size_t>(c)] = cv::Range(total, total + k);
    total += k;
  }
  descriptors = storage.rowRange(0, total);
  return {};
}

// Matches channel by channel (a keypoint only matches one found in the same channel).
void PlanarTargetLocator::match_channels(bool guided, float radius_px) noexcept {
  matches_.clear();
  for (int c = 0; c < kMaxChannels; ++c) {
    const cv::Range tr = template_ranges_[static_cast<std::size_t>(c)];
    const cv::Range ir = image_ranges_[static_cast<std::size_t>(c)];
    if (tr.size() == 0 || ir.size() == 0) continue;
    const cv::Mat q = template_descriptors_.rowRange(tr);
    const cv::Mat t = image_descriptors_.rowRange(ir);
    if (guided) {
      matcher_.match_guided(q, std::span<const cv::Point2f>(predicted_).subspan(static_cast<std::size_t>(tr.start), static_cast<std::size_t>(tr.size())),
                            t, std::span<const cv::KeyPoint>(image_points_).subspan(static_cast<std::size_t>(ir.start), static_cast<std::size_t>(ir.size())),
                            radius_px, config_.match, scratch_matches_);
    } else {
      matcher_.match(q, t, config_.match, scratch_matches_);
    }
    for (const Match& m : scratch_matches_) {
      if (matches_.size() < matches_.capacity()) matches_.push_back({m.query + tr.start, m.train + ir.start, m.distance});
    }
  }
}

int PlanarTargetLocator::template_rows() const noexcept {
  const int per_level = capacity_.max_keypoints * kMaxChannels;
  const int levels = std::max(1, config_.template_levels);
  const int tilt_rows = std::max(0, config_.template_tilt_views) * levels * kMaxChannels *
                        std::min(capacity_.max_keypoints, config_.template_tilt_max_keypoints);
  return per_level * levels + tilt_rows;
}

// Features of one template view (a pyramid level, maybe affine-simulated): detected on a
// reflect-padded copy, kept where they fall inside the view and inside the template, mapped to
// template pixels. Configure time: allocations allowed.
core::Status PlanarTargetLocator::add_template_view(const cv::Mat& view, const cv::Matx23d& view_to_template,
                                                    int max_keypoints, std::vector<cv::KeyPoint>& points,
                                                    cv::Mat& descriptors) {
  const int pad = std::clamp(std::min((capacity_.max_width - view.cols) / 2, (capacity_.max_height - view.rows) / 2), 0,
                             std::max(0, config_.template_pad_px));
  cv::Mat padded;
  cv::copyMakeBorder(view, padded, pad, pad, pad, pad, cv::BORDER_REFLECT101);
  EDGEPOSE_TRY(prepare(padded, false));
  EDGEPOSE_TRY(detect_describe(cv::Rect(0, 0, padded.cols, padded.rows), image_points_, image_storage_,
                               image_descriptors_, image_ranges_));
  const double scale = std::sqrt(std::abs(view_to_template(0, 0) * view_to_template(1, 1) -
                                          view_to_template(0, 1) * view_to_template(1, 0)));
  // FastHessian returns the strongest first per channel; keep up to max_keypoints per channel.
  std::array<int, kMaxChannels> kept{};
  for (std::size_t i = 0; i < image_points_.size(); ++i) {
    cv::KeyPoint kp = image_points_[i];
    const cv::Point2f p = kp.pt - cv::Point2f(static_cast<float>(pad), static_cast<float>(pad));
    if (p.x < 0 || p.y < 0 || p.x >= static_cast<float>(view.cols) || p.y >= static_cast<float>(view.rows)) continue;
    const cv::Vec2d q = view_to_template * cv::Vec3d(p.x, p.y, 1.0);
    if (q[0] < 0 || q[1] < 0 || q[0] >= template_limit_.width || q[1] >= template_limit_.height) continue;
    int& k = kept[static_cast<std::size_t>(std::clamp(kp.class_id, 0, kMaxChannels - 1))];
    if (k >= max_keypoints) continue;
    ++k;
    kp.pt = cv::Point2f(static_cast<float>(q[0]), static_cast<float>(q[1]));
    kp.size *= static_cast<float>(scale);
    points.push_back(kp);
    descriptors.push_back(image_descriptors_.row(static_cast<int>(i)));
  }
  return {};
}

core::Status PlanarTargetLocator::configure_template(const cv::Mat& template_image) noexcept {
  have_template_ = false;
  have_track_ = false;
  if (template_image.empty()) return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "empty template"));
  template_limit_ = template_image.size();
  // A template pyramid (configure time, allocations allowed): features found on the template
  // shrunk by 2, 4, ... describe it as it looks from farther away, where the full-size
  // template's features fall below the image detector's smallest scale. With tilt views, the
  // same for each affine-simulated view (ASIFT sec. 4.1: rotate by phi, blur along x by
  // 0.8 sqrt(t^2 - 1), subsample x by t).
  std::vector<cv::KeyPoint> all_points;
  std::vector<std::uint8_t> all_tilted;
  cv::Mat all_descriptors;
  const int n_tilt = std::max(0, config_.template_tilt_views);
  learning_template_ = true;
  struct Done {
    bool& flag;
    ~Done() { flag = false; }
  } done{learning_template_};
  try {
    for (int view = 0; view <= n_tilt; ++view) {
      cv::Mat view_image = template_image;
      cv::Matx23d to_template(1, 0, 0, 0, 1, 0);  // view px -> template px
      int max_kp = capacity_.max_keypoints;
      if (view > 0) {
        const double t = std::max(1.0f, config_.template_tilt);
        const double phi = M_PI * (view - 1) / n_tilt;
        const double c = std::cos(phi), s = std::sin(phi);
        const double w = template_image.cols, h = template_image.rows;
        const double rw = std::abs(c) * w + std::abs(s) * h, rh = std::abs(s) * w + std::abs(c) * h;
        // p_rot = Rot(phi) (p - centre) + rotated centre
        const cv::Matx23d rot(c, -s, 0.5 * rw - (c * 0.5 * w - s * 0.5 * h), s, c, 0.5 * rh - (s * 0.5 * w + c * 0.5 * h));
        cv::Mat rotated;
        cv::warpAffine(template_image, rotated, rot, cv::Size(static_cast<int>(std::ceil(rw)), static_cast<int>(std::ceil(rh))),
                       cv::INTER_LINEAR, cv::BORDER_REFLECT101);
        cv::GaussianBlur(rotated, rotated, cv::Size(0, 0), 0.8 * std::sqrt(t * t - 1.0), 0.01);
        cv::resize(rotated, view_image, cv::Size(), 1.0 / t, 1.0, cv::INTER_AREA);
        const double sx = static_cast<double>(rotated.cols) / view_image.cols;
        // p = Rot(-phi) (p_rot - rotated centre) + centre, p_rot = (sx x, y)
        const double ox = 0.5 * rw, oy = 0.5 * rh;
        to_template = cv::Matx23d(c * sx, s, -c * ox - s * oy + 0.5 * w, -s * sx, c, s * ox - c * oy + 0.5 * h);
        max_kp = std::min(max_kp, config_.template_tilt_max_keypoints);
        // The view is shown only where the rotated template was: mask the reflected corners
        // out by keeping keypoints whose template position lies inside the template.
      }
      cv::Mat level_image = view_image;
      for (int level = 0; level < std::max(1, config_.template_levels); ++level) {
        if (level > 0) {
          cv::Mat smaller;
          cv::resize(level_image, smaller, cv::Size(), config_.template_scale_step, config_.template_scale_step, cv::INTER_AREA);
          level_image = smaller;
          if (std::min(level_image.cols, level_image.rows) < kMinTemplateLevelPx) break;
        }
        // A tilted view's rotated canvas can outgrow the capacity (the image size): its larger
        // levels are skipped (the untilted view covers near range), the smaller ones kept.
        if (view > 0 && (level_image.cols > capacity_.max_width || level_image.rows > capacity_.max_height)) continue;
        const double sx = static_cast<double>(view_image.cols) / level_image.cols;
        const double sy = static_cast<double>(view_image.rows) / level_image.rows;
        const cv::Matx23d& A = to_template;
        const cv::Matx23d level_to_template(A(0, 0) * sx, A(0, 1) * sy, A(0, 2), A(1, 0) * sx, A(1, 1) * sy, A(1, 2));
        const std::size_t before = all_points.size();
        EDGEPOSE_TRY(add_template_view(level_image, level_to_template, max_kp, all_points, all_descriptors));
        for (std::size_t i = before; i < all_points.size(); ++i) all_tilted.push_back(view > 0 ? 1 : 0);
      }
    }
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "OpenCV: %s", e.msg.c_str()));
  }
  // Group by channel: matching runs channel by channel over contiguous rows.
  template_points_.clear();
  template_tilted_.clear();
  int total = 0;
  for (int c = 0; c < kMaxChannels; ++c) {
    const int begin = total;
    for (std::size_t i = 0; i < all_points.size() && total < template_storage_.rows; ++i) {
      if (all_points[i].class_id != c) continue;
      template_points_.push_back(all_points[i]);
      template_tilted_.push_back(all_tilted[i]);
      all_descriptors.row(static_cast<int>(i)).copyTo(template_storage_.row(total));
      ++total;
    }
    template_ranges_[static_cast<std::size_t>(c)] = cv::Range(begin, total);
  }
  template_descriptors_ = template_storage_.rowRange(0, total);
  if (static_cast<int>(template_points_.size()) < config_.min_template_keypoints) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "template has %zu usable features, need >= %d (use a more textured template)",
                                       template_points_.size(), config_.min_template_keypoints));
  }
  template_size_ = template_image.size();
  if (config_.dense.enabled) {
    // The photometric template: channel 0 as the image side sees it (grey, or the colour
    // model's intensity E). A template over the capacity goes without (prepare refuses it).
    if (prepare(template_image, false)) {
      const core::Status dense = dense_.configure(channels_[0].clone());
      if (!dense) return dense;
    }
  }
  have_template_ = true;
  if (have_target_) {
    have_target_ = false;  // object points depend on the template: the caller sets the target again
  }
  return {};
}

core::Status PlanarTargetLocator::configure_target(double width_m, double height_m,
                                                   const CameraIntrinsics& camera) noexcept {
  if (!have_template_) return core::fail(core::make_error(core::Errc::invalid_state, kWhere, "configure_template first"));
  if (!(width_m > 0.0) || !(height_m > 0.0)) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "target size must be > 0 m, got %g x %g",
                                       width_m, height_m));
  }
  if (camera.width <= 0 || camera.height <= 0) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "camera has no image size"));
  }
  camera_ = camera;
  camera_.distortion = camera.distortion.clone();  // not the caller's buffer
  pinhole_ = camera;
  // A new Mat, not `= cv::Mat::zeros(...)`: a MatExpr is written into the shared buffer.
  pinhole_.distortion = cv::Mat(1, 5, CV_64F, cv::Scalar(0.0));
  lens_ = LensDistortion(camera.K, camera.distortion);
  // Template pixel (u, v) -> target (x, y, 0): origin at the template centre, x right, y down.
  metres_per_px_x_ = static_cast<float>(width_m / template_size_.width);
  metres_per_px_y_ = static_cast<float>(height_m / template_size_.height);
  have_target_ = true;
  return {};
}

// Predicted image positions of the template features under H. While tracking, the tilted
// views' features are left out (parked far off the image, so guided matching skips them) when H
// foreshortens the target by less than kTiltedFrom: they describe a ~2:1 look and are two
// thirds of the template. (A full search keeps them: its refinement gains inliers from them.)
void PlanarTargetLocator::predict(const cv::Matx33d& H) noexcept {
  predicted_.clear();
  const cv::Point2f c(0.5f * static_cast<float>(template_size_.width), 0.5f * static_cast<float>(template_size_.height));
  const cv::Vec3d q = H * cv::Vec3d(c.x, c.y, 1.0);
  const double w = q[2], u = q[0] / w, v = q[1] / w;
  // Jacobian of the homography at the centre, and its singular values' ratio (closed form).
  const double a = (H(0, 0) - u * H(2, 0)) / w, b = (H(0, 1) - u * H(2, 1)) / w;
  const double d = (H(1, 0) - v * H(2, 0)) / w, e = (H(1, 1) - v * H(2, 1)) / w;
  const double s1 = a * a + b * b + d * d + e * e, det = std::abs(a * e - b * d);
  const double disc = std::sqrt(std::max(0.0, s1 * s1 - 4.0 * det * det));
  const double ratio = std::sqrt((s1 + disc) / std::max(1e-12, s1 - disc));
  const bool use_tilted = !tracking_now_ || ratio >= kTiltedFrom;
  for (std::size_t i = 0; i < template_points_.size(); ++i) {
    const bool tilted = i < template_tilted_.size() && template_tilted_[i] != 0;
    predicted_.push_back(tilted && !use_tilted ? cv::Point2f(-1e6f, -1e6f) : apply(H, template_points_[i].pt));
  }
}

void PlanarTargetLocator::collect(const std::vector<Match>& matches) noexcept {
  src_.clear();
  dst_.clear();
  match_of_src_.clear();
  for (std::size_t i = 0; i < matches.size(); ++i) {
    src_.push_back(template_points_[static_cast<std::size_t>(matches[i].query)].pt);
    dst_.push_back(image_points_[static_cast<std::size_t>(matches[i].train)].pt);
    match_of_src_.push_back(static_cast<int>(i));
  }
}

// USAC_MAGSAC on the putative matches (Barath et al., MAGSAC++, CVPR 2020, as OpenCV's USAC
// framework implements it), then guided refinement: re-match every template keypoint within a
// shrinking window around its predicted position and refit by least squares on the inliers.
bool PlanarTargetLocator::fit_and_refine(HomographyEstimate& est) noexcept {
  try {
    collect(matches_);
    if (src_.size() < 4) return false;
    // allocation boundary: findHomography's USAC solver and its output Mat.
    mask_.assign(src_.size(), 0);
    cv::Mat H = cv::findHomography(src_, dst_, cv::USAC_MAGSAC, config_.usac_threshold_px, mask_,
                                   config_.usac_max_iterations, config_.usac_confidence);
    if (H.empty()) return false;
    cv::Matx33d Hx(H);
    // Kept on failure too: the fine pass starts from it.
    est.H_image_template = Hx;
    est.inliers = cv::countNonZero(mask_);
    float radius = config_.refine_radius_px;
    for (int pass = 0; pass < config_.refine_iterations; ++pass) {
      predict(Hx);
      match_channels(true, radius);
      collect(matches_);
      // Keep those that the current H already explains to within the window, then refit.
      std::size_t kept = 0;
      for (std::size_t i = 0; i < src_.size(); ++i) {
        const cv::Point2f d = apply(Hx, src_[i]) - dst_[i];
        if (std::sqrt(d.x * d.x + d.y * d.y) <= std::max(static_cast<double>(radius) * 0.5, config_.refine_inlier_px)) {
          src_[kept] = src_[i];
          dst_[kept] = dst_[i];
          ++kept;
        }
      }
      src_.resize(kept);
      dst_.resize(kept);
      if (kept < 8) return false;
      // Least squares + LM over the inliers (method 0).
      cv::Mat Hr = cv::findHomography(src_, dst_, 0);
      if (Hr.empty()) return false;
      Hx = cv::Matx33d(Hr);
      radius = std::max(3.0f, radius * 0.5f);
    }
    double sse = 0.0;
    int inliers = 0;
    for (std::size_t i = 0; i < src_.size(); ++i) {
      const cv::Point2f d = apply(Hx, src_[i]) - dst_[i];
      const double e2 = static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y;
      if (e2 <= config_.refine_inlier_px * config_.refine_inlier_px) {
        sse += e2;
        src_[static_cast<std::size_t>(inliers)] = src_[i];
        dst_[static_cast<std::size_t>(inliers)] = dst_[i];
        ++inliers;
      }
    }
    src_.resize(static_cast<std::size_t>(inliers));
    dst_.resize(static_cast<std::size_t>(inliers));
    est.H_image_template = Hx;
    est.inliers = inliers;
    est.homography_rms_px = inliers > 0 ? std::sqrt(sse / inliers) : 0.0;
    est.inlier_ratio = est.matches > 0 ? static_cast<double>(inliers) / est.matches : 0.0;
    const float w = static_cast<float>(template_size_.width);
    const float h = static_cast<float>(template_size_.height);
    est.corners_px = {apply(Hx, {0, 0}), apply(Hx, {w, 0}), apply(Hx, {w, h}), apply(Hx, {0, h})};
  } catch (const cv::Exception&) {
    return false;  // a degenerate configuration: no target
  }
  return true;
}

// Evidence checks: enough inliers, a large enough share of the matches, and a projected
// quadrilateral that is convex, non-mirrored and big enough to be the target.
bool PlanarTargetLocator::plausible(const HomographyEstimate& est) const noexcept {
  if (est.inliers < config_.min_inliers) return false;
  if (!est.tracked && est.inlier_ratio < config_.min_inlier_ratio) return false;
  double area2 = 0.0;
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f a = est.corners_px[static_cast<std::size_t>(i)];
    const cv::Point2f b = est.corners_px[static_cast<std::size_t>((i + 1) % 4)];
    const cv::Point2f c = est.corners_px[static_cast<std::size_t>((i + 2) % 4)];
    const double cross = static_cast<double>(b.x - a.x) * (c.y - b.y) - static_cast<double>(b.y - a.y) * (c.x - b.x);
    const int s = cross > 0 ? 1 : -1;
    if (cross > 0 && sign < 0) return false;
    if (cross < 0 && sign > 0) return false;
    sign = s;
    area2 += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  // Template corners tl, tr, br, bl are clockwise in image coordinates (y down): positive area.
  return sign > 0 && 0.5 * area2 >= config_.min_area_px2;
}

core::Result<PlanarTargetLocator::HomographyEstimate> PlanarTargetLocator::locate_homography(
    const cv::Mat& image) noexcept {
  return homography_impl(image, false);
}

core::Result<PlanarTargetLocator::HomographyEstimate> PlanarTargetLocator::homography_impl(const cv::Mat& image,
                                                                                            bool rgb) noexcept {
  if (!have_template_) return core::fail(core::make_error(core::Errc::invalid_state, kWhere, "no template configured"));
  EDGEPOSE_TRY(prepare(image, rgb));
  HomographyEstimate est;
  // Tracking: detect only in a window around the predicted target, match near the prediction.
  if (config_.tracking && have_track_) {
    const cv::Rect window = window_of(last_H_, config_.track_margin_px, image.size());
    if (window.width >= 64 && window.height >= 64) {
      tracking_now_ = true;
      struct Done {
        bool& flag;
        ~Done() { flag = false; }
      } done{tracking_now_};
      EDGEPOSE_TRY(detect_describe(window, image_points_, image_storage_, image_descriptors_, image_ranges_));
      undistort_keypoints();
      est.blur_sigma_px = blur_sigma_px_;
      est.motion_blur_px = kernel_.length_px;
      est.motion_angle_deg = kernel_.angle_deg;
      est.deblurred = deblurred_;
      predict(last_H_);
      match_channels(true, config_.track_radius_px);
      est.keypoints = static_cast<int>(image_points_.size());
      est.matches = static_cast<int>(matches_.size());
      est.tracked = true;
      if (fit_and_refine(est) && plausible(est)) {
        est.found = true;
        last_H_ = est.H_image_template;
        return est;
      }
      est = HomographyEstimate{};  // lost: fall back to a full search
    }
  }
  have_track_ = false;
  EDGEPOSE_TRY(detect_describe(cv::Rect(0, 0, image.cols, image.rows), image_points_, image_storage_,
                               image_descriptors_, image_ranges_));
  undistort_keypoints();
  est.blur_sigma_px = blur_sigma_px_;
  est.motion_blur_px = kernel_.length_px;
  est.motion_angle_deg = kernel_.angle_deg;
  est.deblurred = deblurred_;
  match_channels(false, 0.0f);
  est.keypoints = static_cast<int>(image_points_.size());
  est.matches = static_cast<int>(matches_.size());
  const bool coarse_ok = fit_and_refine(est) && plausible(est);
  if (!coarse_ok || est.corners_px[0] == est.corners_px[2]) quad_of(est);
  if (config_.fine_upsample && est.inliers >= config_.fine_min_inliers && small_quad(est, image.size())) {
    // Coarse to fine: a far target (<= fine_max_px across) is searched again in its window
    // upsampled 2x, where its small texture reaches the detector's scales and rBRIEF's patch;
    // matching is guided by the coarse homography. The better of the two is kept.
    HomographyEstimate coarse = est;
    HomographyEstimate fine;
    fine.blur_sigma_px = est.blur_sigma_px;
    fine.motion_blur_px = est.motion_blur_px;
    fine.motion_angle_deg = est.motion_angle_deg;
    if (fine_pass(est.H_image_template, image.size(), fine) && (!coarse_ok || fine.inliers > coarse.inliers)) {
      fine.fine = true;
      est = fine;
      est.found = true;
      last_H_ = est.H_image_template;
      have_track_ = true;
      return est;
    }
    if (coarse_ok) {
      // The fine pass overwrote the inliers: redo the coarse fit (rare: the fine one was weaker).
      EDGEPOSE_TRY(detect_describe(cv::Rect(0, 0, image.cols, image.rows), image_points_, image_storage_,
                                   image_descriptors_, image_ranges_));
      undistort_keypoints();
      match_channels(false, 0.0f);
      est = coarse;
      if (!fit_and_refine(est) || !plausible(est)) {
        est.found = false;
        return est;
      }
    } else {
      est = coarse;
    }
  }
  if (coarse_ok) {
    est.found = true;
    last_H_ = est.H_image_template;
    have_track_ = true;
  } else {
    est.found = false;
  }
  return est;
}

void PlanarTargetLocator::quad_of(HomographyEstimate& est) const noexcept {
  const float w = static_cast<float>(template_size_.width);
  const float h = static_cast<float>(template_size_.height);
  const cv::Matx33d& H = est.H_image_template;
  est.corners_px = {apply(H, {0, 0}), apply(H, {w, 0}), apply(H, {w, h}), apply(H, {0, h})};
}

bool PlanarTargetLocator::small_quad(const HomographyEstimate& est, cv::Size image) const noexcept {
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  for (const cv::Point2f& p : est.corners_px) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y);
  }
  const float side = std::max(x1 - x0, y1 - y0);
  return side >= 16.0f && side <= static_cast<float>(config_.fine_max_px) && x1 > 0 && y1 > 0 &&
         x0 < static_cast<float>(image.width) && y0 < static_cast<float>(image.height);
}

// Image keypoints from distorted to undistorted pixels, so that the homography (a pinhole
// model) is fitted where it holds; windows on the image go back through lens_.distort.
void PlanarTargetLocator::undistort_keypoints() noexcept {
  if (lens_.identity()) return;
  for (cv::KeyPoint& kp : image_points_) {
    const cv::Point2d u = lens_.undistort(cv::Point2d(kp.pt.x, kp.pt.y));
    kp.pt = cv::Point2f(static_cast<float>(u.x), static_cast<float>(u.y));
  }
}

// Bounding box in the (distorted) image of the template quad under H (undistorted px), + margin.
cv::Rect PlanarTargetLocator::window_of(const cv::Matx33d& H, float margin, cv::Size image) const noexcept {
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  const float w = static_cast<float>(template_size_.width);
  const float h = static_cast<float>(template_size_.height);
  // The quad's edges bend under distortion: sample each edge, not only the corners.
  const std::array<cv::Point2f, 4> c = {cv::Point2f(0, 0), cv::Point2f(w, 0), cv::Point2f(w, h), cv::Point2f(0, h)};
  for (std::size_t e = 0; e < 4; ++e) {
    for (int k = 0; k < 4; ++k) {
      const cv::Point2f t = c[e] + (c[(e + 1) % 4] - c[e]) * (0.25f * static_cast<float>(k));
      const cv::Point2f u = apply(H, t);
      if (!std::isfinite(u.x) || !std::isfinite(u.y)) continue;
      const cv::Point2d p = lens_.distort(cv::Point2d(u.x, u.y));
      x0 = std::min(x0, static_cast<float>(p.x)); y0 = std::min(y0, static_cast<float>(p.y));
      x1 = std::max(x1, static_cast<float>(p.x)); y1 = std::max(y1, static_cast<float>(p.y));
    }
  }
  if (x1 < x0) return {};
  x0 = std::max(x0 - margin, -1.0f); y0 = std::max(y0 - margin, -1.0f);
  x1 = std::min(x1 + margin, static_cast<float>(image.width) + 1.0f); y1 = std::min(y1 + margin, static_cast<float>(image.height) + 1.0f);
  return cv::Rect(cv::Point(static_cast<int>(x0), static_cast<int>(y0)), cv::Point(static_cast<int>(x1), static_cast<int>(y1))) &
         cv::Rect(0, 0, image.width, image.height);
}

// The window around the coarse quad (+ fine_margin_px), upsampled 2x into the fine planes,
// detected and described there; keypoints mapped back to image pixels; guided matching within
// track_radius_px of the coarse prediction; fit and refine as usual.
bool PlanarTargetLocator::fine_pass(const cv::Matx33d& H, cv::Size image, HomographyEstimate& est) noexcept {
  const cv::Rect window = window_of(H, static_cast<float>(config_.fine_margin_px), image);
  const cv::Size up(2 * window.width, 2 * window.height);
  if (window.width < 16 || window.height < 16 || up.width > fine_buf_[0].cols || up.height > fine_buf_[0].rows) return false;
  // Upsample each channel into the fine planes and detect there: channels_ point at them for
  // the call, then back at the frame's planes.
  const std::array<cv::Mat, kMaxChannels> frame = channels_;
  try {
    for (int c = 0; c < n_channels_; ++c) {
      const auto k = static_cast<std::size_t>(c);
      channels_[k] = cv::Mat(up.height, up.width, CV_8UC1, fine_buf_[k].data);
      cv::resize(frame[k](window), channels_[k], up, 0, 0, cv::INTER_LINEAR);  // allocation boundary
    }
  } catch (const cv::Exception&) {
    channels_ = frame;
    return false;
  }
  const core::Status detected = detect_describe(cv::Rect(0, 0, up.width, up.height), image_points_, image_storage_,
                                                image_descriptors_, image_ranges_);
  channels_ = frame;
  if (!detected) return false;
  const cv::Point2f offset(static_cast<float>(window.x), static_cast<float>(window.y));
  for (cv::KeyPoint& kp : image_points_) {
    kp.pt = kp.pt * 0.5f + offset - cv::Point2f(0.25f, 0.25f);  // INTER_LINEAR 2x: pixel centres
    kp.size *= 0.5f;
  }
  undistort_keypoints();
  predict(H);
  match_channels(true, config_.track_radius_px);
  est.keypoints = static_cast<int>(image_points_.size());
  est.matches = static_cast<int>(matches_.size());
  est.tracked = true;  // guided: the inlier-ratio test of a blind search does not apply
  return fit_and_refine(est) && plausible(est);
}

core::Result<PlanarTargetLocator::Result> PlanarTargetLocator::locate(const cv::Mat& image) noexcept {
  return locate_impl(image, false);
}

core::Result<PlanarTargetLocator::Result> PlanarTargetLocator::locate_impl(const cv::Mat& image, bool rgb) noexcept {
  if (!have_target_) return core::fail(core::make_error(core::Errc::invalid_state, kWhere, "no target configured"));
  if (image.cols != camera_.width || image.rows != camera_.height) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "image is %dx%d, the camera's intrinsics are for %dx%d", image.cols, image.rows,
                                       camera_.width, camera_.height));
  }
  Result out;
  const bool searched_a_track = config_.tracking && have_track_;
  auto est = homography_impl(image, rgb);
  if (!est) return core::fail(est.error());
  out.homography = *est;
  if (!est->found) return out;
  // The inliers left in src_/dst_ by fit_and_refine: template pixels -> target metres.
  object_m_.clear();
  image_px_.clear();
  const cv::Point2f centre(0.5f * static_cast<float>(template_size_.width), 0.5f * static_cast<float>(template_size_.height));
  for (std::size_t i = 0; i < src_.size(); ++i) {
    object_m_.emplace_back((src_[i].x - centre.x) * metres_per_px_x_, (src_[i].y - centre.y) * metres_per_px_y_, 0.0f);
    image_px_.push_back(dst_[i]);
  }
  const CameraIntrinsics& pnp_camera = lens_.identity() ? camera_ : pinhole_;
  auto pose = solve_planar_pose(object_m_, image_px_, pnp_camera);
  if (!pose || pose->reproj_px > config_.max_reproj_px) {
    have_track_ = false;
    // A tracked window can give a homography whose pose fails (the target moved away from the
    // prediction): search the whole image once before saying no_target.
    if (searched_a_track && est->tracked) return locate_impl(image, rgb);  // have_track_ is false now: once only
    out.homography.found = false;
    return out;
  }
  out.found = true;
  out.status = core::PoseStatus::ok;
  out.T_cam_target = pose->T_cam_target;
  out.covariance = pose->covariance;
  out.reproj_px = pose->reproj_px;
  out.ambiguity_ratio = pose->reproj_px > 0.0 ? pose->other_reproj_px / pose->reproj_px : INFINITY;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rotation(out.covariance.bottomRightCorner<3, 3>(),
                                                                 Eigen::EigenvaluesOnly);
  const double sigma_r_deg = std::sqrt(std::max(0.0, rotation.eigenvalues().maxCoeff())) * 180.0 / M_PI;
  if (out.ambiguity_ratio < config_.min_ambiguity_ratio || !(sigma_r_deg <= config_.max_rotation_sigma_deg)) {
    // The planar ambiguity is unresolved: the position holds, the tilt may be mirrored.
    out.status = core::PoseStatus::degenerate;
    out.degenerate_axes = (1u << 3) | (1u << 4);
  }
  if (config_.dense.enabled && dense_.configured()) {
    // Photometric refinement, then the pose from a grid of template points mapped by it: every
    // pixel of the target weighs in, not only the keypoints' (noisy) positions.
    const DenseHomography::Outcome dense = dense_.refine(channels_[0], est->H_image_template, lens_);
    out.dense_level = dense.level;
    out.dense_error_before = dense.error_before;
    out.dense_error_after = dense.error_after;
    out.dense_zncc = dense.zncc;
    if (dense.accepted) {
      auto refined = grid_pose(dense.H_image_template);
      if (refined) {
        out.T_cam_target = refined->T_cam_target;
        out.dense_refined = true;
        last_H_ = dense.H_image_template;  // a better prediction for the next frame
      }
    }
    if (!out.dense_refined && out.ambiguity_ratio < config_.min_ambiguity_ratio_unrefined) {
      // Keypoints alone, and the photometric check did not confirm them: the tilt is flagged.
      out.status = core::PoseStatus::degenerate;
      out.degenerate_axes = (1u << 3) | (1u << 4);
    }
  }
  return out;
}

// The pose from a dense_grid x dense_grid grid of template points mapped by H (undistorted px).
core::Result<PlanarPoseResult> PlanarTargetLocator::grid_pose(const cv::Matx33d& H) noexcept {
  grid_m_.clear();
  grid_px_.clear();
  const cv::Point2f centre(0.5f * static_cast<float>(template_size_.width), 0.5f * static_cast<float>(template_size_.height));
  const int g = std::max(2, config_.dense_grid);
  for (int j = 0; j < g; ++j) {
    for (int i = 0; i < g; ++i) {
      const cv::Point2f t((static_cast<float>(i) + 0.5f) * static_cast<float>(template_size_.width) / static_cast<float>(g),
                          (static_cast<float>(j) + 0.5f) * static_cast<float>(template_size_.height) / static_cast<float>(g));
      grid_m_.emplace_back((t.x - centre.x) * metres_per_px_x_, (t.y - centre.y) * metres_per_px_y_, 0.0f);
      grid_px_.push_back(apply(H, t));
    }
  }
  return solve_planar_pose(grid_m_, grid_px_, lens_.identity() ? camera_ : pinhole_);
}

core::PoseMsg PlanarTargetLocator::to_pose(const Result& result, const core::FrameMeta& meta,
                                           std::uint64_t sequence) noexcept {
  core::PoseMsg pose;
  pose.parent = "cam";
  pose.child = "target";
  pose.status = result.status;
  pose.sequence = sequence;
  pose.t_capture_ns = meta.stamp.t_sample_ns;
  if (!result.found) return pose;  // identity, NaN covariance, quality 0: nothing to act on
  pose.T_parent_child.matrix() = result.T_cam_target;
  pose.degenerate_axes = result.degenerate_axes;
  pose.covariance = result.covariance;
  const double by_count = std::min(1.0, result.homography.inliers / 100.0);
  const double by_fit = result.reproj_px > 1.0 ? 1.0 / result.reproj_px : 1.0;
  pose.quality = static_cast<float>(by_count * by_fit);
  return pose;
}

core::Result<PlanarTargetLocator::Result> PlanarTargetLocator::locate(const core::ImageView& image) noexcept {
  if (image.empty()) return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "empty image"));
  int type = CV_8UC1;
  switch (image.format) {
    case core::PixelFormat::mono8: type = CV_8UC1; break;
    case core::PixelFormat::bgr8: type = CV_8UC3; break;
    case core::PixelFormat::rgb8: type = CV_8UC3; break;
    default:
      return core::fail(core::make_error(core::Errc::unsupported, kWhere, "pixel format not supported (mono8, bgr8, rgb8)"));
  }
  // A header over the caller's buffer: no copy, no allocation.
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width), type,
                     const_cast<std::byte*>(image.data), image.stride_bytes);
  return locate_impl(view, image.format == core::PixelFormat::rgb8);
}

}  // namespace edgepose::est::planar_target
