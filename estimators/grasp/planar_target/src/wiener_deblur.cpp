// SPDX-License-Identifier: Apache-2.0
// Blur-kernel estimate (cepstrum for linear motion, edge ratio for defocus) and Wiener deconvolution.
#include "edgepose/est/planar_target/wiener_deblur.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "wiener_deblur";
constexpr float kPi = 3.14159265358979f;
cv::Mat head(const cv::Mat& plane, int rows, int cols) { return cv::Mat(rows, cols, plane.type(), plane.data); }
}  // namespace

WienerDeblur::WienerDeblur(const WienerConfig& config, const DeblurConfig& gaussian, int max_width, int max_height)
    : config_(config), gaussian_(gaussian, max_width, max_height), max_width_(max_width), max_height_(max_height) {
  config_.block_px = std::max(32, config_.block_px);
  border_ = static_cast<int>(std::ceil(config_.max_motion_px)) + 8;
  const int w = cv::getOptimalDFTSize(max_width + 2 * border_);
  const int h = cv::getOptimalDFTSize(max_height + 2 * border_);
  image_.create(h, w, CV_32F);
  psf_.create(h, w, CV_32F);
  image_f_.create(h, w, CV_32FC2);
  psf_f_.create(h, w, CV_32FC2);
  const int b = config_.block_px;
  block_.create(b, b, CV_32F);
  block_f_.create(b, b, CV_32FC2);
  power_.create(b, b, CV_32F);
  hann_.create(b, b, CV_32F);
  smooth_.create(b, b, CV_32F);
  cv::createHanningWindow(hann_, hann_.size(), CV_32F);
}

BlurKernel WienerDeblur::estimate(const cv::Mat& grey) noexcept {
  BlurKernel k;
  const int b = config_.block_px;
  if (grey.type() != CV_8UC1 || grey.cols < b || grey.rows < b || grey.cols > max_width_ || grey.rows > max_height_) {
    return k;
  }
  try {
    // Welch: the power spectrum averaged over Hann-windowed, mean-free blocks on a half-
    // overlapping grid; only the most textured ones (largest standard deviation) vote, so a
    // small target on a plain background still sets the estimate.
    const int step = b / 2;
    const int nx = (grey.cols - b) / step + 1, ny = (grey.rows - b) / step + 1;
    std::size_t candidates = 0;
    for (int by = 0; by < ny; ++by) {
      for (int bx = 0; bx < nx && candidates < texture_.size(); ++bx) {
        cv::Scalar mean, sd;
        cv::meanStdDev(grey(cv::Rect(bx * step, by * step, b, b)), mean, sd);
        texture_[candidates++] = {static_cast<float>(sd[0]), by * nx + bx};
      }
    }
    const std::size_t use = std::min(candidates, static_cast<std::size_t>(std::max(1, config_.blocks)));
    std::partial_sort(texture_.begin(), texture_.begin() + static_cast<std::ptrdiff_t>(use),
                      texture_.begin() + static_cast<std::ptrdiff_t>(candidates),
                      [](const Texture& x, const Texture& y) { return x.sd > y.sd; });
    power_.setTo(0.0f);
    int blocks = 0;
    for (std::size_t i = 0; i < use; ++i) {
      if (!(texture_[i].sd > 0.0f)) break;
      const int bx = texture_[i].index % nx, by = texture_[i].index / nx;
      grey(cv::Rect(bx * step, by * step, b, b)).convertTo(block_, CV_32F);
      block_ -= cv::mean(block_)[0];
      cv::multiply(block_, hann_, block_);
      cv::dft(block_, block_f_, cv::DFT_COMPLEX_OUTPUT);  // allocation boundary
      for (int y = 0; y < b; ++y) {
        const cv::Vec2f* f = block_f_.ptr<cv::Vec2f>(y);
        float* p = power_.ptr<float>(y);
        for (int x = 0; x < b; ++x) p[x] += f[x][0] * f[x][0] + f[x][1] * f[x][1];
      }
      ++blocks;
    }
    if (blocks == 0) return k;
    // Cepstrum: IDFT of log power (mean removed).
    double mean_log = 0.0;
    for (int y = 0; y < b; ++y) {
      float* p = power_.ptr<float>(y);
      for (int x = 0; x < b; ++x) {
        p[x] = std::log(p[x] / static_cast<float>(blocks) + 1e-3f);
        mean_log += p[x];
      }
    }
    power_ -= mean_log / (b * b);
    // log power is real and even: its forward DFT is real (and the inverse's up to scale).
    // (An inverse DFT of a one-channel Mat would read it as CCS-packed: not what this is.)
    cv::dft(power_, block_f_, cv::DFT_COMPLEX_OUTPUT);
    for (int y = 0; y < b; ++y) {
      const cv::Vec2f* f = block_f_.ptr<cv::Vec2f>(y);
      float* o = block_.ptr<float>(y);
      for (int x = 0; x < b; ++x) o[x] = f[x][0] / static_cast<float>(b * b);
    }
    // Origin to the centre (quadrant swap), then a high-pass (minus a sigma 2 px blur): the
    // scene's cepstrum is a smooth ridge along its dominant edge directions, a motion's a sharp
    // peak at its length.
    const int h = b / 2;
    for (int y = 0; y < b; ++y) {
      for (int x = 0; x < b; ++x) power_.at<float>((y + h) % b, (x + h) % b) = block_.at<float>(y, x);
    }
    cv::GaussianBlur(power_, smooth_, cv::Size(0, 0), 2.0, 0.0, cv::BORDER_REFLECT);
    cv::subtract(power_, smooth_, block_);
  } catch (const cv::Exception&) {
    return k;
  }
  // A box of length L along theta has log|H| constant across theta, so its cepstrum lies on the
  // line through the origin along theta, with negative peaks at +-L. A straight scene edge also
  // puts a line through the origin, but a smooth one: so each sample along a ray is taken
  // relative to its neighbours 1.5 px in and out (a radial second difference), and scored
  // against all directions at the same radius: (median - value) / (1.4826 MAD), over theta in
  // 1 deg steps (half plane: the cepstrum of a real image is point-symmetric), r in 0.5 px.
  const float c0 = static_cast<float>(b / 2);
  auto at = [&](float x, float y) {  // bilinear, in the centred cepstrum
    const float fx = c0 + x, fy = c0 + y;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
    const float* r0 = block_.ptr<float>(y0);
    const float* r1 = block_.ptr<float>(y0 + 1);
    return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x0 + 1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x0 + 1]);
  };
  const float rmax = std::min(config_.max_motion_px, static_cast<float>(b / 2) - 4.0f);
  const float rmin = std::max(2.0f, config_.min_motion_px);
  float best_score = 0.0f;
  float best_r = 0.0f, best_theta = 0.0f;
  for (float r = rmin; r <= rmax; r += 0.5f) {
    for (std::size_t t = 0; t < kDirections; ++t) {
      const float th = static_cast<float>(t) * kPi / static_cast<float>(kDirections);
      const float c = std::cos(th), s = std::sin(th);
      ring_[t] = at(r * c, r * s) - 0.5f * (at((r - 1.5f) * c, (r - 1.5f) * s) + at((r + 1.5f) * c, (r + 1.5f) * s));
    }
    const auto mid = static_cast<std::ptrdiff_t>(kDirections / 2);
    std::copy(ring_.begin(), ring_.end(), dev_.begin());
    std::nth_element(dev_.begin(), dev_.begin() + mid, dev_.end());
    const float median = dev_[static_cast<std::size_t>(mid)];
    for (std::size_t i = 0; i < kDirections; ++i) dev_[i] = std::abs(ring_[i] - median);
    std::nth_element(dev_.begin(), dev_.begin() + mid, dev_.end());
    const float sigma = 1.4826f * dev_[static_cast<std::size_t>(mid)];
    if (!(sigma > 0.0f)) continue;
    for (std::size_t t = 0; t < kDirections; ++t) {
      const float score = (median - ring_[t]) / sigma;
      if (score > best_score) {
        best_score = score;
        best_r = r;
        best_theta = static_cast<float>(t) * 180.0f / static_cast<float>(kDirections);
      }
    }
  }
  last_score_ = best_score;
  if (best_score >= config_.min_peak_score) {
    k.kind = BlurKernel::Kind::motion;
    k.length_px = best_r;
    k.angle_deg = best_theta;
    return k;
  }
  const float sigma = gaussian_.estimate_sigma(grey);
  if (sigma >= gaussian_.config().min_sigma_px) {
    k.kind = BlurKernel::Kind::gaussian;
    k.sigma_px = sigma;
  }
  return k;
}

// The PSF centred on the origin of a rows x cols plane (wrapped), unit sum: a line of the
// motion's length (1/4 px sampling, bilinear splats) or a sampled Gaussian.
void WienerDeblur::make_psf(const BlurKernel& kernel, int rows, int cols) noexcept {
  cv::Mat p = head(psf_, rows, cols);
  p.setTo(0.0f);
  auto splat = [&](float x, float y, float w) {
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    auto add = [&](int xx, int yy, float ww) { p.at<float>((yy % rows + rows) % rows, (xx % cols + cols) % cols) += ww; };
    add(x0, y0, w * (1 - fx) * (1 - fy));
    add(x0 + 1, y0, w * fx * (1 - fy));
    add(x0, y0 + 1, w * (1 - fx) * fy);
    add(x0 + 1, y0 + 1, w * fx * fy);
  };
  if (kernel.kind == BlurKernel::Kind::motion) {
    const float c = std::cos(kernel.angle_deg * kPi / 180.0f), s = std::sin(kernel.angle_deg * kPi / 180.0f);
    const int samples = std::max(1, static_cast<int>(std::lround(kernel.length_px * 4.0f)));
    for (int i = 0; i < samples; ++i) {
      const float t = kernel.length_px * ((static_cast<float>(i) + 0.5f) / static_cast<float>(samples) - 0.5f);
      splat(t * c, t * s, 1.0f / static_cast<float>(samples));
    }
  } else {
    const int r = static_cast<int>(std::ceil(3.0f * kernel.sigma_px));
    const float inv = -0.5f / (kernel.sigma_px * kernel.sigma_px);
    float sum = 0.0f;
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) sum += std::exp(static_cast<float>(x * x + y * y) * inv);
    }
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) splat(static_cast<float>(x), static_cast<float>(y), std::exp(static_cast<float>(x * x + y * y) * inv) / sum);
    }
  }
}

core::Status WienerDeblur::deconvolve(const cv::Mat& grey, const BlurKernel& kernel, cv::Mat& out) noexcept {
  if (grey.type() != CV_8UC1 || grey.empty() || grey.cols > max_width_ || grey.rows > max_height_) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "expected 8-bit grey within capacity"));
  }
  if (kernel.kind == BlurKernel::Kind::none) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "no blur kernel to deconvolve"));
  }
  const int rows = cv::getOptimalDFTSize(grey.rows + 2 * border_);
  const int cols = cv::getOptimalDFTSize(grey.cols + 2 * border_);
  cv::Mat img = head(image_, rows, cols), spec = head(image_f_, rows, cols), hspec = head(psf_f_, rows, cols);
  try {
    // Reflect-pad to the DFT size: the periodic extension then has no jumps at the borders.
    cv::Mat inner = img(cv::Rect(border_, border_, grey.cols, grey.rows));
    grey.convertTo(inner, CV_32F);
    const int right = cols - grey.cols - border_, bottom = rows - grey.rows - border_;
    for (int y = border_; y < border_ + grey.rows; ++y) {
      float* row = img.ptr<float>(y);
      for (int x = 0; x < border_; ++x) row[x] = row[border_ + std::min(grey.cols - 1, border_ - x)];
      for (int x = 0; x < right; ++x) row[border_ + grey.cols + x] = row[border_ + std::max(0, grey.cols - 2 - x)];
    }
    for (int y = 0; y < border_; ++y) img.row(border_ + std::min(grey.rows - 1, border_ - y)).copyTo(img.row(y));
    for (int y = 0; y < bottom; ++y) img.row(border_ + std::max(0, grey.rows - 2 - y)).copyTo(img.row(border_ + grey.rows + y));
    make_psf(kernel, rows, cols);
    cv::dft(img, spec, cv::DFT_COMPLEX_OUTPUT);                         // allocation boundary
    cv::dft(head(psf_, rows, cols), hspec, cv::DFT_COMPLEX_OUTPUT);
    const float K = config_.noise_to_signal;
    for (int y = 0; y < rows; ++y) {
      cv::Vec2f* g = spec.ptr<cv::Vec2f>(y);
      const cv::Vec2f* h = hspec.ptr<cv::Vec2f>(y);
      for (int x = 0; x < cols; ++x) {
        // conj(H) G / (|H|^2 + K)
        const float hr = h[x][0], hi = h[x][1], gr = g[x][0], gi = g[x][1];
        const float inv = 1.0f / (hr * hr + hi * hi + K);
        g[x] = cv::Vec2f((hr * gr + hi * gi) * inv, (hr * gi - hi * gr) * inv);
      }
    }
    cv::dft(spec, img, cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
    out.create(grey.rows, grey.cols, CV_8UC1);
    img(cv::Rect(border_, border_, grey.cols, grey.rows)).convertTo(out, CV_8U);
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "OpenCV: %s", e.msg.c_str()));
  }
  return {};
}

}  // namespace edgepose::est::planar_target
