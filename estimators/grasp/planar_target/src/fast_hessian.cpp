// SPDX-License-Identifier: Apache-2.0
// Fast-Hessian detector: box filters on an integral image (Bay et al. 2008, sec. 3.2-3.3).
#include "edgepose/est/planar_target/fast_hessian.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "fast_hessian";
constexpr float kPi = 3.14159265358979f;
}  // namespace

FastHessian::FastHessian(const FastHessianConfig& config, int max_width, int max_height)
    : config_(config), max_width_(max_width), max_height_(max_height) {
  config_.octaves = std::max(1, config_.octaves);
  config_.intervals = std::max(3, config_.intervals);
  config_.init_sample_px = std::max(1, config_.init_sample_px);
  integral_.resize(static_cast<std::size_t>(max_width + 1) * static_cast<std::size_t>(max_height + 1));
  for (int o = 0; o < config_.octaves; ++o) {
    for (int i = 0; i < config_.intervals; ++i) {
      Layer layer;
      layer.lobe = (1 << (o + 1)) * (i + 1) + 1;  // sec. 3.3: 9, 15, 21, 27 | 15, 27, 39, 51 | ...
      layer.step = config_.init_sample_px << o;
      const int cols = max_width / layer.step + 1;
      const int rows = max_height / layer.step + 1;
      layer.response.resize(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows));
      layers_.push_back(std::move(layer));
    }
  }
  candidates_.reserve(static_cast<std::size_t>(max_width / config_.init_sample_px) *
                      static_cast<std::size_t>(max_height / config_.init_sample_px) / 16 + 64);
}

void FastHessian::build_integral(const cv::Mat& gray) noexcept {
  const int w1 = width_ + 1;
  std::fill(integral_.begin(), integral_.begin() + w1, 0);
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* src = gray.ptr<std::uint8_t>(y);
    std::int32_t* above = integral_.data() + static_cast<std::size_t>(y) * w1;
    std::int32_t* row = above + w1;
    row[0] = 0;
    std::int32_t run = 0;
    for (int x = 0; x < width_; ++x) {
      run += src[x];
      row[x + 1] = above[x + 1] + run;
    }
  }
}

// Sec. 3.2, Fig. 1: Dyy is three stacked lobes (l tall, 2l-1 wide) weighted +1 -2 +1, Dxx its
// transpose, Dxy four l x l squares around the centre with a one-pixel gap, weighted + - - +.
// Responses are normalised by the filter area (3l)^2; det = Dxx Dyy - (0.9 Dxy)^2, Eq. (4).
void FastHessian::fill_layer(Layer& layer) noexcept {
  const int l = layer.lobe;
  const int half = (3 * l - 1) / 2;
  const int step = layer.step;
  layer.cols = width_ / step + 1;
  layer.rows = height_ / step + 1;
  // Each box sum is four integral-image taps at fixed offsets from the centre: precompute them.
  const std::ptrdiff_t w1 = width_ + 1;
  struct Tap {
    std::ptrdiff_t offset;
    int weight;
  };
  std::array<Tap, 32> yy{}, xx{}, xy{};
  int nyy = 0, nxx = 0, nxy = 0;
  auto add_box = [&](std::array<Tap, 32>& taps, int& n, int x0, int y0, int x1, int y1, int w) {
    taps[static_cast<std::size_t>(n++)] = {(y1 + 1) * w1 + (x1 + 1), w};
    taps[static_cast<std::size_t>(n++)] = {y0 * w1 + (x1 + 1), -w};
    taps[static_cast<std::size_t>(n++)] = {(y1 + 1) * w1 + x0, -w};
    taps[static_cast<std::size_t>(n++)] = {y0 * w1 + x0, w};
  };
  add_box(yy, nyy, -(l - 1), -half, l - 1, half, 1);                  // whole Dyy window ...
  add_box(yy, nyy, -(l - 1), -half + l, l - 1, -half + 2 * l - 1, -3);  // ... minus 3x the middle lobe
  add_box(xx, nxx, -half, -(l - 1), half, l - 1, 1);
  add_box(xx, nxx, -half + l, -(l - 1), -half + 2 * l - 1, l - 1, -3);
  add_box(xy, nxy, -l, -l, -1, -1, 1);
  add_box(xy, nxy, 1, -l, l, -1, -1);
  add_box(xy, nxy, -l, 1, -1, l, -1);
  add_box(xy, nxy, 1, 1, l, l, 1);
  const float inv_area = 1.0f / static_cast<float>(9 * l * l);
  const int gx0 = (half + step - 1) / step;
  const int gx1 = (width_ - 1 - half) / step;  // inclusive
  for (int gy = 0; gy < layer.rows; ++gy) {
    const int cy = gy * step;
    float* out = layer.response.data() + static_cast<std::size_t>(gy) * layer.cols;
    if (cy - half < 0 || cy + half >= height_) {
      std::fill(out, out + layer.cols, 0.0f);  // too close to the border for this filter
      continue;
    }
    std::fill(out, out + std::min(gx0, layer.cols), 0.0f);
    if (gx1 + 1 < layer.cols) std::fill(out + std::max(0, gx1 + 1), out + layer.cols, 0.0f);
    const std::int32_t* row = integral_.data() + static_cast<std::ptrdiff_t>(cy) * w1;
    for (int gx = gx0; gx <= gx1; ++gx) {
      const std::int32_t* c = row + gx * step;
      int syy = 0, sxx = 0, sxy = 0;
#pragma GCC unroll 16
      for (int k = 0; k < 8; ++k) syy += yy[static_cast<std::size_t>(k)].weight * c[yy[static_cast<std::size_t>(k)].offset];
#pragma GCC unroll 16
      for (int k = 0; k < 8; ++k) sxx += xx[static_cast<std::size_t>(k)].weight * c[xx[static_cast<std::size_t>(k)].offset];
#pragma GCC unroll 16
      for (int k = 0; k < 16; ++k) sxy += xy[static_cast<std::size_t>(k)].weight * c[xy[static_cast<std::size_t>(k)].offset];
      const float dxx = static_cast<float>(sxx) * inv_area;
      const float dyy = static_cast<float>(syy) * inv_area;
      const float dxy = static_cast<float>(sxy) * inv_area;
      out[gx] = dxx * dyy - 0.81f * dxy * dxy;
    }
  }
}

// Intensity centroid (Rublee et al. 2011, sec. 3.2): theta = atan2(m01, m10) over a disc.
float FastHessian::orientation_deg(const cv::Mat& gray, float x, float y, float radius) const noexcept {
  const int r = std::max(3, static_cast<int>(std::lround(radius)));
  const int stride = std::max(1, r / 15);
  const int cx = static_cast<int>(std::lround(x));
  const int cy = static_cast<int>(std::lround(y));
  double m10 = 0.0;
  double m01 = 0.0;
  for (int dy = -r; dy <= r; dy += stride) {
    const int py = cy + dy;
    if (py < 0 || py >= height_) continue;
    const std::uint8_t* row = gray.ptr<std::uint8_t>(py);
    for (int dx = -r; dx <= r; dx += stride) {
      const int px = cx + dx;
      if (px < 0 || px >= width_ || dx * dx + dy * dy > r * r) continue;
      m10 += dx * row[px];
      m01 += dy * row[px];
    }
  }
  float deg = static_cast<float>(std::atan2(m01, m10)) * 180.0f / kPi;
  return deg < 0.0f ? deg + 360.0f : deg;
}

core::Status FastHessian::detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out) noexcept {
  out.clear();
  if (gray.type() != CV_8UC1 || gray.empty()) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "expected an 8-bit grey image"));
  }
  if (gray.cols > max_width_ || gray.rows > max_height_) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "image %dx%d exceeds capacity %dx%d",
                                       gray.cols, gray.rows, max_width_, max_height_));
  }
  width_ = gray.cols;
  height_ = gray.rows;
  build_integral(gray);
  for (Layer& layer : layers_) fill_layer(layer);

  candidates_.clear();
  const int n = config_.intervals;
  for (int o = 0; o < config_.octaves; ++o) {
    for (int i = 1; i + 1 < n; ++i) {
      const Layer& below = layers_[static_cast<std::size_t>(o * n + i - 1)];
      const Layer& mid = layers_[static_cast<std::size_t>(o * n + i)];
      const Layer& above = layers_[static_cast<std::size_t>(o * n + i + 1)];
      const int cols = mid.cols;
      // The largest filter of the three decides where all three are valid.
      const int margin = (3 * above.lobe - 1) / 2 / mid.step + 1;
      auto at = [cols](const Layer& L, int x, int y) { return L.response[static_cast<std::size_t>(y) * cols + x]; };
      for (int gy = margin; gy < mid.rows - margin; ++gy) {
        for (int gx = margin; gx < cols - margin; ++gx) {
          const float v = at(mid, gx, gy);
          if (v < config_.threshold) continue;
          bool is_max = true;  // 3x3x3 non-maximum suppression, sec. 3.3
          for (int dy = -1; dy <= 1 && is_max; ++dy) {
            for (int dx = -1; dx <= 1 && is_max; ++dx) {
              if (at(below, gx + dx, gy + dy) >= v || at(above, gx + dx, gy + dy) >= v) is_max = false;
              if ((dx != 0 || dy != 0) && at(mid, gx + dx, gy + dy) >= v) is_max = false;
            }
          }
          if (!is_max) continue;
          // Quadratic fit in (x, y, s) (Brown & Lowe 2002): offset = -H^-1 g from central differences.
          const float gxd = 0.5f * (at(mid, gx + 1, gy) - at(mid, gx - 1, gy));
          const float gyd = 0.5f * (at(mid, gx, gy + 1) - at(mid, gx, gy - 1));
          const float gsd = 0.5f * (at(above, gx, gy) - at(below, gx, gy));
          const float hxx = at(mid, gx + 1, gy) + at(mid, gx - 1, gy) - 2.0f * v;
          const float hyy = at(mid, gx, gy + 1) + at(mid, gx, gy - 1) - 2.0f * v;
          const float hss = at(above, gx, gy) + at(below, gx, gy) - 2.0f * v;
          const float hxy = 0.25f * (at(mid, gx + 1, gy + 1) - at(mid, gx - 1, gy + 1) - at(mid, gx + 1, gy - 1) +
                                     at(mid, gx - 1, gy - 1));
          const float hxs = 0.25f * (at(above, gx + 1, gy) - at(above, gx - 1, gy) - at(below, gx + 1, gy) +
                                     at(below, gx - 1, gy));
          const float hys = 0.25f * (at(above, gx, gy + 1) - at(above, gx, gy - 1) - at(below, gx, gy + 1) +
                                     at(below, gx, gy - 1));
          const cv::Matx33f H(hxx, hxy, hxs, hxy, hyy, hys, hxs, hys, hss);
          cv::Vec3f off(0.0f, 0.0f, 0.0f);
          if (std::abs(cv::determinant(H)) > 1e-12f) off = -(H.inv() * cv::Vec3f(gxd, gyd, gsd));
          if (std::abs(off[0]) >= 1.0f || std::abs(off[1]) >= 1.0f || std::abs(off[2]) >= 1.0f) continue;
          const float x = (static_cast<float>(gx) + off[0]) * static_cast<float>(mid.step);
          const float y = (static_cast<float>(gy) + off[1]) * static_cast<float>(mid.step);
          const float lobe_step = static_cast<float>(above.lobe - mid.lobe);
          const float filter_px = 3.0f * (static_cast<float>(mid.lobe) + off[2] * lobe_step);
          const float sigma = 1.2f * filter_px / 9.0f;  // sec. 3.3: 9x9 filters ~ sigma 1.2
          if (candidates_.size() < candidates_.capacity()) {
            candidates_.emplace_back(cv::Point2f(x, y), 20.0f * sigma, -1.0f, v, o);
          }
        }
      }
    }
  }
  // Keep the strongest; then orient and assign the rBRIEF level (its patch is 31 px there).
  const std::size_t keep = std::min(candidates_.size(), static_cast<std::size_t>(std::max(0, config_.max_keypoints)));
  std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(keep), candidates_.end(),
                    [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  if (out.capacity() < keep) out.reserve(static_cast<std::size_t>(config_.max_keypoints));  // first call only
  for (std::size_t k = 0; k < keep; ++k) {
    cv::KeyPoint kp = candidates_[k];
    const float level_f = std::log(kp.size / 31.0f) / std::log(config_.orb_scale_factor);
    kp.octave = std::clamp(static_cast<int>(std::lround(level_f)), 0, config_.orb_levels - 1);
    const float patch_px = 31.0f * std::pow(config_.orb_scale_factor, static_cast<float>(kp.octave));
    kp.angle = orientation_deg(gray, kp.pt.x, kp.pt.y, 0.5f * patch_px);
    out.push_back(kp);
  }
  return {};
}

}  // namespace edgepose::est::planar_target
