// SPDX-License-Identifier: Apache-2.0
// Inverse-compositional Lucas-Kanade for an 8-dof homography (Baker & Matthews, "Lucas-Kanade
// 20 years on: a unifying framework", IJCV 56(3), 2004, sec. 3.2 and 4.1 for the robust,
// reweighted variant), over the template's high-gradient pixels (a sparse set, as direct
// visual odometry does), with a per-step gain/bias fit so a darker or brighter target still aligns.
#include "edgepose/est/planar_target/dense_homography.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <opencv2/imgproc.hpp>

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "dense_homography";
constexpr int kMinLevelPx = 24;  ///< coarser template levels are not built

cv::Point2d map(const cv::Matx33d& G, double u, double v) {
  const double w = G(2, 0) * u + G(2, 1) * v + G(2, 2);
  return {(G(0, 0) * u + G(0, 1) * v + G(0, 2)) / w, (G(1, 0) * u + G(1, 1) * v + G(1, 2)) / w};
}
}  // namespace

DenseHomography::DenseHomography(const DenseAlignConfig& config, int max_width, int max_height) : config_(config) {
  half_.create((max_height + 1) / 2, (max_width + 1) / 2, CV_8UC1);
}

core::Status DenseHomography::configure(const cv::Mat& template_grey) {
  levels_.clear();
  if (template_grey.empty() || template_grey.type() != CV_8UC1) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "template must be 8-bit, one channel"));
  }
  template_size_ = template_grey.size();
  const double W = template_grey.cols, H = template_grey.rows, R = 0.5 * std::max(W, H);
  N_ = cv::Matx33d(1 / R, 0, -0.5 * W / R, 0, 1 / R, -0.5 * H / R, 0, 0, 1);
  const int n_max = std::max(16, config_.max_points);
  cv::Mat level = template_grey;
  try {
    while (std::min(level.cols, level.rows) >= kMinLevelPx) {
      Level out;
      const double sx = level.cols / W, sy = level.rows / H;
      out.scale = std::sqrt(sx * sy);
      cv::Mat gx, gy;
      cv::Sobel(level, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
      cv::Sobel(level, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
      // One pixel per grid cell (the strongest gradient), cells sized for ~n_max pixels.
      const int cell = std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(level.cols) * level.rows / n_max))));
      for (int y0 = 2; y0 < level.rows - 2; y0 += cell) {
        for (int x0 = 2; x0 < level.cols - 2; x0 += cell) {
          int bx = -1, by = -1;
          float best = 4.0f;  // |grad|^2 of 2 grey levels per px: flat cells give nothing
          for (int y = y0; y < std::min(y0 + cell, level.rows - 2); ++y) {
            for (int x = x0; x < std::min(x0 + cell, level.cols - 2); ++x) {
              const float a = gx.at<float>(y, x), b = gy.at<float>(y, x);
              if (a * a + b * b > best) {
                best = a * a + b * b;
                bx = x;
                by = y;
              }
            }
          }
          if (bx < 0) continue;
          // Level pixel centre -> template px (INTER_AREA halving: x_full = (x + 0.5) / s - 0.5).
          const double xf = (bx + 0.5) / sx - 0.5, yf = (by + 0.5) / sy - 0.5;
          const double u = (xf - 0.5 * W) / R, v = (yf - 0.5 * H) / R;
          const double gu = gx.at<float>(by, bx) * sx * R, gv = gy.at<float>(by, bx) * sy * R;
          const double s = gu * u + gv * v;
          Pixel p;
          p.u = static_cast<float>(u);
          p.v = static_cast<float>(v);
          p.t = level.at<std::uint8_t>(by, bx);
          p.sd = {static_cast<float>(gu * u), static_cast<float>(gu * v), static_cast<float>(gu),
                  static_cast<float>(gv * u), static_cast<float>(gv * v), static_cast<float>(gv),
                  static_cast<float>(-s * u), static_cast<float>(-s * v)};
          out.pixels.push_back(p);
        }
      }
      levels_.push_back(std::move(out));
      cv::Mat smaller;
      cv::resize(level, smaller, cv::Size((level.cols + 1) / 2, (level.rows + 1) / 2), 0, 0, cv::INTER_AREA);
      level = smaller;
    }
  } catch (const cv::Exception& e) {
    levels_.clear();
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "OpenCV: %s", e.msg.c_str()));
  }
  std::size_t most = 0;
  for (const Level& l : levels_) most = std::max(most, l.pixels.size());
  value_.assign(most, 0.0f);
  valid_.assign(most, 0);
  residual_.assign(most, 0.0f);
  weight_.assign(most, 1.0f);
  abs_scratch_.assign(most, 0.0f);
  return {};
}

int DenseHomography::sample(const Level& level, const cv::Mat& image, double image_scale, const LensDistortion& lens,
                            const cv::Matx33d& G) noexcept {
  int n = 0;
  const double off = 0.5 * image_scale - 0.5;  // full px -> INTER_AREA level px
  for (std::size_t i = 0; i < level.pixels.size(); ++i) {
    const Pixel& p = level.pixels[i];
    cv::Point2d q = lens.distort(map(G, p.u, p.v));
    q = q * image_scale + cv::Point2d(off, off);
    valid_[i] = 0;
    if (!(q.x >= 0.0 && q.y >= 0.0 && q.x < image.cols - 1 && q.y < image.rows - 1)) continue;
    const int x0 = static_cast<int>(q.x), y0 = static_cast<int>(q.y);
    const float fx = static_cast<float>(q.x - x0), fy = static_cast<float>(q.y - y0);
    const std::uint8_t* r0 = image.ptr<std::uint8_t>(y0) + x0;
    const std::uint8_t* r1 = r0 + image.step[0];
    value_[i] = (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
    valid_[i] = 1;
    ++n;
  }
  return n;
}

double DenseHomography::robust_sigma(int n) noexcept {
  if (n <= 0) return 1.0;
  const auto mid = abs_scratch_.begin() + n / 2;
  std::nth_element(abs_scratch_.begin(), mid, abs_scratch_.begin() + n);
  return std::max(0.5, 1.4826 * static_cast<double>(*mid));
}

// Gain and bias (I ~ a T + b, weighted least squares), residuals e = (I - b) / a - T, then the
// Huber weights for sigma (measured when sigma <= 0). Returns the valid count.
namespace {
template <class Pixels>
bool fit_gain(const Pixels& pixels, const std::vector<float>& value, const std::vector<unsigned char>& valid,
              const std::vector<float>& weight, double& a, double& b) {
  double sw = 0, st = 0, si = 0, stt = 0, sti = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (!valid[i]) continue;
    const double w = weight[i], t = pixels[i].t, v = value[i];
    sw += w; st += w * t; si += w * v; stt += w * t * t; sti += w * t * v;
  }
  const double det = sw * stt - st * st;
  if (sw <= 0 || det <= 1e-9 * sw * sw) return false;
  a = (sw * sti - st * si) / det;
  b = (si - a * st) / sw;
  return a > 0.05;  // a negative or vanishing gain is not the target
}
}  // namespace

double DenseHomography::cost(const Level& level, const cv::Mat& image, double image_scale, const LensDistortion& lens,
                             const cv::Matx33d& G, double& sigma, int& valid) noexcept {
  valid = sample(level, image, image_scale, lens, G);
  if (valid < 16) return INFINITY;
  std::fill(weight_.begin(), weight_.end(), 1.0f);
  double a = 1, b = 0, s = sigma;
  for (int pass = 0; pass < 3; ++pass) {
    if (!fit_gain(level.pixels, value_, valid_, weight_, a, b)) return INFINITY;
    int k = 0;
    for (std::size_t i = 0; i < level.pixels.size(); ++i) {
      if (!valid_[i]) continue;
      residual_[i] = static_cast<float>((value_[i] - b) / a - level.pixels[i].t);
      abs_scratch_[static_cast<std::size_t>(k++)] = std::abs(residual_[i]);
    }
    if (sigma <= 0.0) s = robust_sigma(k);
    const double c = config_.huber_k * s;
    for (std::size_t i = 0; i < level.pixels.size(); ++i) {
      const double e = std::abs(residual_[i]);
      weight_[i] = valid_[i] ? static_cast<float>(e <= c ? 1.0 : c / e) : 0.0f;
    }
  }
  if (sigma <= 0.0) sigma = s;
  const double c = config_.huber_k * s;
  double sum = 0.0;
  double st = 0, si = 0, stt = 0, sii = 0, sti = 0;
  for (std::size_t i = 0; i < level.pixels.size(); ++i) {
    if (!valid_[i]) continue;
    sum += std::min(static_cast<double>(std::abs(residual_[i])), c);
    const double t = level.pixels[i].t, v = value_[i];
    st += t; si += v; stt += t * t; sii += v * v; sti += t * v;
  }
  const double n = valid;
  const double vt = stt - st * st / n, vi = sii - si * si / n;
  zncc_ = vt > 0 && vi > 0 ? (sti - st * si / n) / std::sqrt(vt * vi) : 0.0;
  return sum / valid;
}

int DenseHomography::iterate(const Level& level, const cv::Mat& image, double image_scale, const LensDistortion& lens,
                             int iterations, cv::Matx33d& G) noexcept {
  std::fill(weight_.begin(), weight_.end(), 1.0f);
  const int need = std::max(16, static_cast<int>(config_.min_valid_share * static_cast<double>(level.pixels.size())));
  int done = 0;
  for (; done < iterations; ++done) {
    const int n = sample(level, image, image_scale, lens, G);
    if (n < need) return -1;
    double a = 1, b = 0;
    if (!fit_gain(level.pixels, value_, valid_, weight_, a, b)) return -1;
    int k = 0;
    for (std::size_t i = 0; i < level.pixels.size(); ++i) {
      if (!valid_[i]) continue;
      residual_[i] = static_cast<float>((value_[i] - b) / a - level.pixels[i].t);
      abs_scratch_[static_cast<std::size_t>(k++)] = std::abs(residual_[i]);
    }
    const double c = config_.huber_k * robust_sigma(k);
    Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
    Eigen::Matrix<double, 8, 1> g = Eigen::Matrix<double, 8, 1>::Zero();
    for (std::size_t i = 0; i < level.pixels.size(); ++i) {
      if (!valid_[i]) {
        weight_[i] = 0.0f;
        continue;
      }
      const double e = residual_[i];
      const double w = std::abs(e) <= c ? 1.0 : c / std::abs(e);
      weight_[i] = static_cast<float>(w);
      const Eigen::Map<const Eigen::Matrix<float, 8, 1>> sd(level.pixels[i].sd.data());
      const Eigen::Matrix<double, 8, 1> j = sd.cast<double>();
      A.selfadjointView<Eigen::Lower>().rankUpdate(j, w);
      g.noalias() += (w * e) * j;
    }
    const Eigen::LDLT<Eigen::Matrix<double, 8, 8>> ldlt(A.selfadjointView<Eigen::Lower>());
    if (ldlt.info() != Eigen::Success) return -1;
    const Eigen::Matrix<double, 8, 1> dp = ldlt.solve(g);
    if (!dp.allFinite()) return -1;
    // W(x; p) <- W(x; p) o W(x; dp)^-1 (sec. 3.2), dp's homography I + [p1 p2 p3; p4 p5 p6; p7 p8 0].
    const cv::Matx33d D(1 + dp[0], dp[1], dp[2], dp[3], 1 + dp[4], dp[5], dp[6], dp[7], 1);
    G = G * D.inv();
    if (dp.cwiseAbs().maxCoeff() < 1e-6) {
      ++done;
      break;
    }
  }
  return done;
}

DenseHomography::Outcome DenseHomography::refine(const cv::Mat& image, const cv::Matx33d& H,
                                                 const LensDistortion& lens) noexcept {
  Outcome out;
  out.H_image_template = H;
  if (!config_.enabled || levels_.empty() || image.empty() || image.type() != CV_8UC1) return out;
  // Image px per template px at the template centre: sqrt |det J|.
  const double cx = 0.5 * template_size_.width, cy = 0.5 * template_size_.height;
  const cv::Vec3d q = H * cv::Vec3d(cx, cy, 1.0);
  const double w = q[2], u = q[0] / w, v = q[1] / w;
  const double det = ((H(0, 0) - u * H(2, 0)) * (H(1, 1) - v * H(2, 1)) - (H(0, 1) - u * H(2, 1)) * (H(1, 0) - v * H(2, 0))) / (w * w);
  const double s = std::sqrt(std::abs(det));
  if (!(s > 1e-4)) return out;
  // The level whose pixel is closest to one image pixel.
  const int L = std::clamp(static_cast<int>(std::lround(std::log2(1.0 / s))), 0, static_cast<int>(levels_.size()) - 1);
  out.level = L;
  const cv::Matx33d Ninv = N_.inv();
  cv::Matx33d G = H * Ninv;
  double sigma = -1.0;
  int valid = 0;
  out.error_before = cost(levels_[static_cast<std::size_t>(L)], image, 1.0, lens, G, sigma, valid);
  if (!std::isfinite(out.error_before)) return out;
  try {
    if (config_.coarse_iterations > 0 && L + 1 < static_cast<int>(levels_.size()) && image.cols <= 2 * half_.cols &&
        image.rows <= 2 * half_.rows) {
      cv::Mat half(image.rows / 2, image.cols / 2, CV_8UC1, half_.data);
      cv::resize(image, half, half.size(), 0, 0, cv::INTER_AREA);  // allocation boundary: resize's row buffers
      if (iterate(levels_[static_cast<std::size_t>(L + 1)], half, 0.5, lens, config_.coarse_iterations, G) < 0) {
        G = H * Ninv;  // the coarse level diverged: start the fine level from the input
      }
    }
  } catch (const cv::Exception&) {
    G = H * Ninv;
  }
  out.iterations = iterate(levels_[static_cast<std::size_t>(L)], image, 1.0, lens, config_.iterations, G);
  if (out.iterations < 0) return out;
  out.error_after = cost(levels_[static_cast<std::size_t>(L)], image, 1.0, lens, G, sigma, valid);
  out.points = valid;
  out.zncc = zncc_;
  const cv::Matx33d Hr = G * N_;
  const double Wt = template_size_.width, Ht = template_size_.height;
  double diag = 0.0;
  std::array<cv::Point2d, 4> before{};
  const std::array<cv::Point2d, 4> corners = {cv::Point2d(0, 0), cv::Point2d(Wt, 0), cv::Point2d(Wt, Ht), cv::Point2d(0, Ht)};
  for (std::size_t i = 0; i < 4; ++i) {
    before[i] = map(H, corners[i].x, corners[i].y);
    const cv::Point2d after = map(Hr, corners[i].x, corners[i].y);
    out.corner_shift_px = std::max(out.corner_shift_px, std::hypot(after.x - before[i].x, after.y - before[i].y));
  }
  diag = std::max(std::hypot(before[2].x - before[0].x, before[2].y - before[0].y),
                  std::hypot(before[3].x - before[1].x, before[3].y - before[1].y));
  const double limit = std::max({config_.max_corner_shift_px, config_.max_corner_shift_rel * diag,
                                 zncc_ >= config_.wide_min_zncc ? config_.wide_shift_rel * diag : 0.0});
  const bool enough = valid >= static_cast<int>(config_.min_valid_share * static_cast<double>(levels_[static_cast<std::size_t>(L)].pixels.size()));
  if (enough && std::isfinite(out.error_after) && out.error_after < out.error_before && out.corner_shift_px <= limit) {
    out.accepted = true;
    out.H_image_template = Hr * (1.0 / Hr(2, 2));
  }
  return out;
}

}  // namespace edgepose::est::planar_target
