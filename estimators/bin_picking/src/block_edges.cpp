// SPDX-License-Identifier: Apache-2.0
// Top-face segmentation and sub-pixel edges of the block (OpenCV imgproc for the coarse step;
// the fine step is plain loops over preallocated buffers).
#include "edgepose/est/bin_picking/block_edges.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace edgepose::est::binpick {

namespace {
constexpr const char* kWhere = "block_edges";
constexpr double kStepPx = 0.5;  ///< profile sample spacing along the normal
constexpr double kMinSideFacePx = 0.3;  ///< narrower visible side faces: one edge
constexpr double kMaxSideFacePx = 8.0;  ///< wider: two separate edges, the nearest peak is right

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::array<Eigen::Vector2d, 4>& c) {
  double s = 0.0;
  for (std::size_t i = 0; i < 4; ++i) s += cross2(c[i], c[(i + 1) % 4]);
  return 0.5 * s;
}

// Bilinear grey value at (x, y); false outside the image.
bool bilinear(const cv::Mat& img, double x, double y, float& out) {
  if (!(x >= 0.0 && y >= 0.0 && x < img.cols - 1 && y < img.rows - 1)) return false;
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0);
  const float fy = static_cast<float>(y - y0);
  const std::uint8_t* r0 = img.ptr<std::uint8_t>(y0) + x0;
  const std::uint8_t* r1 = img.ptr<std::uint8_t>(y0 + 1) + x0;
  const float top = r0[0] + fx * static_cast<float>(r0[1] - r0[0]);
  const float bottom = r1[0] + fx * static_cast<float>(r1[1] - r1[0]);
  out = top + fy * (bottom - top);
  return true;
}
}  // namespace

void order_corners(std::array<Eigen::Vector2d, 4>& c) noexcept {
  if (signed_area(c) > 0.0) std::swap(c[1], c[3]);
  if ((c[1] - c[0]).squaredNorm() < (c[2] - c[1]).squaredNorm()) std::rotate(c.begin(), c.begin() + 1, c.end());
  const Eigen::Vector2d d = c[1] - c[0];
  if (d.x() < 0.0 || (d.x() == 0.0 && d.y() < 0.0)) std::rotate(c.begin(), c.begin() + 2, c.end());
}

BlockEdges::BlockEdges(const BlockEdgesConfig& config, int width, int height)
    : config_(config), width_(width), height_(height) {
  config_.coarse_shrink = std::clamp(config_.coarse_shrink, 1, 8);
  small_.create(height_ / config_.coarse_shrink, width_ / config_.coarse_shrink, CV_8UC1);
  mask_.create(small_.size(), CV_8UC1);
  contours_.reserve(256);
  const double diag = std::hypot(static_cast<double>(width_), static_cast<double>(height_));
  const auto per_side = static_cast<std::size_t>(diag / std::max(0.5, config_.sample_spacing_px)) + 4;
  for (auto& p : points_) p.reserve(per_side);
  const auto profile = static_cast<std::size_t>(
      (std::max(config_.search_inside_px + config_.search_outside_px, 2.0 * config_.refine_window_px + kMaxSideFacePx)) / kStepPx) + 4;
  profile_.resize(profile);
  gradient_.resize(profile);
  mean_gradient_.resize(profile);
  offsets_.reserve(per_side);
  gauss_table_.resize(static_cast<std::size_t>(2.0 * (static_cast<double>(profile) * kStepPx + 2.0) / 0.05) + 1);
}

core::Result<bool> BlockEdges::segment(const cv::Mat& grey, TopFace& face) noexcept {
  if (grey.type() != CV_8UC1 || grey.cols != width_ || grey.rows != height_) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "need a %dx%d mono8 image, got %dx%d type %d",
                                       width_, height_, grey.cols, grey.rows, grey.type()));
  }
  const int s = config_.coarse_shrink;
  face.candidates = 0;
  double best_area = 0.0;
  cv::RotatedRect best;
  try {
    // allocation boundary: resize, threshold (Otsu's histogram) and findContours allocate inside OpenCV.
    cv::resize(grey, small_, small_.size(), 0.0, 0.0, cv::INTER_AREA);
    const int type = (config_.polarity == BlockPolarity::bright ? cv::THRESH_BINARY : cv::THRESH_BINARY_INV) | cv::THRESH_OTSU;
    cv::threshold(small_, mask_, 0.0, 255.0, type);
    contours_.clear();
    cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    const double s2 = static_cast<double>(s) * s;
    for (const auto& contour : contours_) {
      const double area = cv::contourArea(contour) * s2;
      if (area < config_.min_area_px2) continue;
      const cv::RotatedRect rr = cv::minAreaRect(contour);
      const double lo = std::min(rr.size.width, rr.size.height);
      const double hi = std::max(rr.size.width, rr.size.height);
      if (lo <= 0.0) continue;
      const double rect = static_cast<double>(rr.size.width) * rr.size.height * s2;
      if (area / rect < config_.min_rectangularity) continue;
      const double aspect = hi / lo;
      if (aspect < config_.min_aspect || aspect > config_.max_aspect) continue;
      // Contrast: mean inside the rectangle (shrunk) against a ring just outside it.
      cv::Point2f pts[4];
      rr.points(pts);
      const cv::Point2f centre = rr.center;
      double in_sum = 0.0, out_sum = 0.0;
      int in_n = 0, out_n = 0;
      for (int k = 0; k < 4; ++k) {
        for (int j = 1; j < 8; ++j) {
          const cv::Point2f e = pts[k] + (pts[(k + 1) % 4] - pts[k]) * (static_cast<float>(j) / 8.0f);
          const cv::Point2f radial = e - centre;
          const float r = std::hypot(radial.x, radial.y);
          if (r <= 0.0f) continue;
          const cv::Point2f u = radial * (1.0f / r);
          const cv::Point2f pin = centre + radial * 0.5f;
          const cv::Point2f pout = e + u * 3.0f;
          float v = 0.0f;
          if (bilinear(small_, pin.x, pin.y, v)) {
            in_sum += v;
            ++in_n;
          }
          if (bilinear(small_, pout.x, pout.y, v)) {
            out_sum += v;
            ++out_n;
          }
        }
      }
      if (in_n == 0 || out_n == 0) continue;
      double contrast = in_sum / in_n - out_sum / out_n;
      if (config_.polarity == BlockPolarity::dark) contrast = -contrast;
      if (contrast < config_.min_contrast) continue;
      ++face.candidates;
      if (area > best_area) {
        best_area = area;
        best = rr;
      }
    }
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "OpenCV: %s", e.msg.c_str()));
  }
  if (face.candidates == 0) return false;
  cv::Point2f pts[4];
  best.points(pts);
  for (int k = 0; k < 4; ++k) {
    // Pixel centres: coarse pixel i covers full pixels s*i .. s*i + s - 1.
    const Eigen::Vector2d p((pts[k].x + 0.5) * s - 0.5, (pts[k].y + 0.5) * s - 0.5);
    if (p.x() < 2.0 || p.y() < 2.0 || p.x() > width_ - 3.0 || p.y() > height_ - 3.0) return false;  // cut by the border
    face.corners_px[static_cast<std::size_t>(k)] = p;
  }
  order_corners(face.corners_px);
  return true;
}

bool BlockEdges::refine(const cv::Mat& grey, const std::array<Eigen::Vector2d, 4>& approx, double window_px,
                        TopFace& face, const std::array<double, 4>* side_face_px) noexcept {
  if (grey.type() != CV_8UC1 || grey.cols != width_ || grey.rows != height_) return false;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& c : approx) centre += 0.25 * c;
  const bool wide = window_px <= 0.0;
  const float sign = config_.polarity == BlockPolarity::bright ? -1.0f : 1.0f;  // outward: top face -> darker
  std::array<Eigen::Vector3d, 4> lines;
  // Sides with a hidden side face first: their edges are single steps and give the blur width
  // the two-edge model of the others uses.
  std::array<std::size_t, 4> order{};
  std::size_t n_order = 0;
  for (int visible = 0; visible < 2; ++visible) {
    for (std::size_t k = 0; k < 4; ++k) {
      const bool v = !wide && side_face_px != nullptr && (*side_face_px)[k] > kMinSideFacePx;
      if (v == (visible == 1)) order[n_order++] = k;
    }
  }
  double sigma_sum = 0.0;
  int sigma_n = 0;
  for (const std::size_t k : order) {
    const bool two_edge = !wide && side_face_px != nullptr && (*side_face_px)[k] > kMinSideFacePx;
    const bool measure_blur = !wide && !two_edge;
    const double s_from = wide ? -config_.search_inside_px : -window_px;
    const double s_to = wide ? config_.search_outside_px : window_px + (two_edge ? kMaxSideFacePx : 0.0);
    const std::size_t n_prof = std::min(profile_.size(), static_cast<std::size_t>((s_to - s_from) / kStepPx) + 1);
    std::fill(mean_gradient_.begin(), mean_gradient_.end(), 0.0f);
    offsets_.clear();
    face.side_bias_px[k] = 0.0;
    auto& pts = points_[k];
    pts.clear();
    const Eigen::Vector2d a = approx[k];
    const Eigen::Vector2d b = approx[(k + 1) % 4];
    const double len = (b - a).norm();
    if (len < 8.0) return false;
    const Eigen::Vector2d d = (b - a) / len;
    Eigen::Vector2d n(-d.y(), d.x());
    if (n.dot(0.5 * (a + b) - centre) < 0.0) n = -n;  // outward
    const double margin = std::max(0.08 * len, 4.0);
    int expected = 0;
    for (double t = margin; t <= len - margin && pts.size() < pts.capacity(); t += config_.sample_spacing_px) {
      ++expected;
      const Eigen::Vector2d p = a + t * d;
      bool inside = true;
      for (std::size_t i = 0; i < n_prof && inside; ++i) {
        const Eigen::Vector2d q = p + (s_from + kStepPx * static_cast<double>(i)) * n;
        float sum = 0.0f;
        for (int j = -1; j <= 1 && inside; ++j) {  // three taps across the normal against noise
          float v = 0.0f;
          inside = bilinear(grey, q.x() + j * d.x(), q.y() + j * d.y(), v);
          sum += v;
        }
        profile_[i] = sum;
      }
      if (!inside) continue;
      float gmax = 0.0f;
      for (std::size_t i = 1; i + 1 < n_prof; ++i) {
        gradient_[i] = sign * (profile_[i + 1] - profile_[i - 1]) / (3.0f * 2.0f * static_cast<float>(kStepPx));
        gmax = std::max(gmax, gradient_[i]);
      }
      if (!wide) {
        for (std::size_t i = 1; i + 1 < n_prof; ++i) mean_gradient_[i] += gradient_[i];
      }
      const float thresh = std::max(static_cast<float>(config_.min_gradient), 0.3f * gmax);
      // Wide pass: the first peak met from the inside is the top face's edge (a visible side face
      // lies beyond it). Narrow pass: the peak nearest the predicted edge.
      std::size_t pick = 0;
      double pick_dist = 1e9;
      for (std::size_t i = 2; i + 2 < n_prof; ++i) {
        const float g = gradient_[i];
        if (g < thresh || g < gradient_[i - 1] || g <= gradient_[i + 1]) continue;
        const double dist = std::abs(s_from + kStepPx * static_cast<double>(i));
        if (wide) {
          pick = i;
          break;
        }
        if (dist < pick_dist) {
          pick_dist = dist;
          pick = i;
        }
      }
      if (pick == 0) continue;
      if (!wide && pick_dist > window_px) continue;  // the far edge of a wide side face
      const double g0 = gradient_[pick - 1], g1 = gradient_[pick], g2 = gradient_[pick + 1];
      const double den = g0 - 2.0 * g1 + g2;
      const double off = den < 0.0 ? std::clamp(0.5 * (g0 - g2) / den, -0.5, 0.5) : 0.0;
      const double s_edge = s_from + kStepPx * (static_cast<double>(pick) + off);
      pts.push_back(p + s_edge * n);
      offsets_.push_back(s_edge);
    }
    double s_single = 0.0;
    if (!wide && !pts.empty() && mean_peak(s_from, n_prof, s_single)) {
      if (measure_blur) {
        double sigma = 0.0;
        if (blur_width(s_from, n_prof, s_single, sigma)) {
          sigma_sum += sigma;
          ++sigma_n;
        }
      } else {
        const double sigma = sigma_n > 0 ? sigma_sum / sigma_n : 0.9;
        double bias = 0.0;
        if (two_edge_bias(s_from, n_prof, s_single, sigma, bias)) {
          // Move the side's points by the bias; drop those whose peak was another edge.
          std::size_t kept = 0;
          for (std::size_t i = 0; i < pts.size(); ++i) {
            if (std::abs(offsets_[i] - s_single) > 1.0) continue;
            pts[kept++] = pts[i] - bias * n;
          }
          pts.resize(kept);
          face.side_bias_px[k] = bias;
        }
      }
    }
    if (expected == 0 || static_cast<double>(pts.size()) < config_.min_side_coverage * expected || pts.size() < 5) return false;
    double sigma = 0.0;
    if (!fit_line(pts, lines[k], sigma)) return false;
    face.line_sigma_px[k] = sigma;
    face.line_points[k] = static_cast<int>(pts.size());
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d x = lines[(k + 3) % 4].cross(lines[k]);  // corner k: end of side k-1, start of side k
    if (std::abs(x.z()) < 1e-12) return false;
    face.corners_px[k] = x.head<2>() / x.z();
  }
  return true;
}

// The local maximum of the side's mean gradient profile nearest 0, to sub-pixel (parabola):
// what the per-point peaks estimate on average.
bool BlockEdges::mean_peak(double s_from, std::size_t n_prof, double& s_peak) const noexcept {
  std::size_t pk = 0;
  double best = 1e9;
  for (std::size_t i = 2; i + 2 < n_prof; ++i) {
    const float g = mean_gradient_[i];
    if (g <= 0.0f || g < mean_gradient_[i - 1] || g <= mean_gradient_[i + 1]) continue;
    const double d = std::abs(s_from + kStepPx * static_cast<double>(i));
    if (d < best) {
      best = d;
      pk = i;
    }
  }
  if (pk == 0) return false;
  const double g0 = mean_gradient_[pk - 1], g1 = mean_gradient_[pk], g2 = mean_gradient_[pk + 1];
  const double den = g0 - 2.0 * g1 + g2;
  s_peak = s_from + kStepPx * (static_cast<double>(pk) + (den < 0.0 ? std::clamp(0.5 * (g0 - g2) / den, -0.5, 0.5) : 0.0));
  return true;
}

// A single blurred step's gradient is a Gaussian: its width from the second moment of the
// positive part within +-2.5 px of the peak.
bool BlockEdges::blur_width(double s_from, std::size_t n_prof, double s_peak, double& sigma) const noexcept {
  double m0 = 0.0, m2 = 0.0;
  for (std::size_t i = 1; i + 1 < n_prof; ++i) {
    const double ds = s_from + kStepPx * static_cast<double>(i) - s_peak;
    if (std::abs(ds) > 2.5 || mean_gradient_[i] <= 0.0f) continue;
    m0 += mean_gradient_[i];
    m2 += mean_gradient_[i] * ds * ds;
  }
  if (m0 <= 0.0) return false;
  sigma = std::clamp(std::sqrt(m2 / m0), 0.4, 2.5);
  return true;
}

// The side's mean gradient profile against a1 G(s - s0) + a2 G(s - s0 - w), G a Gaussian of
// the measured blur width: the top edge at s0 (a1 > 0) and the side face's far edge w beyond.
// s0 and w by grid search (a table of G on the 0.05 px grid), a1 and a2 by linear least
// squares. bias = s_peak - s0: how far the merged peak sits outside the top edge.
bool BlockEdges::two_edge_bias(double s_from, std::size_t n_prof, double s_peak, double sigma, double& bias) noexcept {
  constexpr double kGrid = 0.05;
  const double inv = 1.0 / (2.0 * sigma * sigma);
  const int half = static_cast<int>(gauss_table_.size() / 2);
  for (int j = -half; j <= half; ++j) {
    const double x = j * kGrid;
    gauss_table_[static_cast<std::size_t>(j + half)] = static_cast<float>(std::exp(-x * x * inv));
  }
  auto G = [&](double x) -> double {
    const long j = std::lround(x / kGrid);
    return (j < -half || j > half) ? 0.0 : gauss_table_[static_cast<std::size_t>(j + half)];
  };
  double best_cost = INFINITY, best_s0 = s_peak;
  for (double w = 0.0; w <= kMaxSideFacePx; w += 0.1) {
    for (double s0 = s_peak - w - 0.3; s0 <= s_peak + 0.3; s0 += kGrid) {
      double b11 = 0, b12 = 0, b22 = 0, y1 = 0, y2 = 0, yy = 0;
      for (std::size_t i = 1; i + 1 < n_prof; ++i) {
        const double s = s_from + kStepPx * static_cast<double>(i);
        const double e1 = G(s - s0);
        const double e2 = G(s - s0 - w);
        const double y = mean_gradient_[i];
        b11 += e1 * e1;
        b12 += e1 * e2;
        b22 += e2 * e2;
        y1 += e1 * y;
        y2 += e2 * y;
        yy += y * y;
      }
      const double det = b11 * b22 - b12 * b12;
      double a1 = 0.0, a2 = 0.0, cost = 0.0;
      if (det > 1e-6 * b11 * b22) {
        a1 = (b22 * y1 - b12 * y2) / det;
        a2 = (b11 * y2 - b12 * y1) / det;
        cost = yy - a1 * y1 - a2 * y2;
      } else {  // w ~ 0: one edge
        a1 = b11 > 0.0 ? y1 / b11 : 0.0;
        cost = yy - a1 * y1;
      }
      if (a1 <= 0.0) continue;
      if (cost < best_cost) {
        best_cost = cost;
        best_s0 = s0;
      }
    }
  }
  if (!std::isfinite(best_cost)) return false;
  bias = s_peak - best_s0;
  return true;
}

// Total least squares: the line through the centroid along the principal direction; two rounds
// drop points beyond max(line_inlier_px, 3 sigma).
bool BlockEdges::fit_line(std::vector<Eigen::Vector2d>& pts, Eigen::Vector3d& line, double& sigma) noexcept {
  for (int round = 0; round < 3; ++round) {
    if (pts.size() < 5) return false;
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& p : pts) m += p;
    m /= static_cast<double>(pts.size());
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (const auto& p : pts) {
      const Eigen::Vector2d q = p - m;
      sxx += q.x() * q.x();
      sxy += q.x() * q.y();
      syy += q.y() * q.y();
    }
    // Direction of the largest eigenvalue of [[sxx sxy][sxy syy]]: angle 0.5 atan2(2 sxy, sxx - syy).
    const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
    const Eigen::Vector2d nrm(-std::sin(theta), std::cos(theta));
    line = Eigen::Vector3d(nrm.x(), nrm.y(), -nrm.dot(m));
    double ss = 0.0;
    for (const auto& p : pts) {
      const double r = nrm.dot(p) + line.z();
      ss += r * r;
    }
    sigma = std::sqrt(ss / static_cast<double>(pts.size()));
    if (round == 2) break;
    const double gate = std::max(config_.line_inlier_px, 3.0 * sigma);
    const auto end = std::remove_if(pts.begin(), pts.end(),
                                    [&](const Eigen::Vector2d& p) { return std::abs(nrm.dot(p) + line.z()) > gate; });
    if (end == pts.end()) break;
    pts.erase(end, pts.end());
  }
  return pts.size() >= 5;
}

}  // namespace edgepose::est::binpick
