// SPDX-License-Identifier: Apache-2.0
// Ray-cast renderer of the block on the bin floor (docs/binpick-sim.md, "Rendering").
#include "edgepose/binpick_sim/block_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edgepose/tunnel_sim/hash_random.hpp"

namespace edgepose::binpick_sim {

namespace {

using tunnel_sim::hash_keys;
using tunnel_sim::mix64;
using tunnel_sim::unit_from_hash;

constexpr double kPi = 3.141592653589793;
constexpr std::uint64_t kFloorStream = 0xF1007;
constexpr std::uint64_t kWoodStream = 0x3009;
constexpr std::uint64_t kNoiseStream = 0x5E75;

// 2D value noise in [-1, 1]: hashed lattice values blended with a C1 smoothstep (Perlin 1985).
double value_noise(double x, double y, std::uint64_t seed) noexcept {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  auto lattice = [&](std::int64_t a, std::int64_t b) {
    return 2.0 * unit_from_hash(hash_keys(seed, static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b))) - 1.0;
  };
  const double tx = x - fx;
  const double ty = y - fy;
  const double sx = tx * tx * (3.0 - 2.0 * tx);
  const double sy = ty * ty * (3.0 - 2.0 * ty);
  const double a = lattice(ix, iy) + sx * (lattice(ix + 1, iy) - lattice(ix, iy));
  const double b = lattice(ix, iy + 1) + sx * (lattice(ix + 1, iy + 1) - lattice(ix, iy + 1));
  return a + sy * (b - a);
}

// Ray-box intersection by slabs (Kay & Kajiya 1986) in the box frame. Returns the entry
// distance and the entry face (axis 0..2, sign), or t = inf when the ray misses.
struct BoxHit {
  double t = std::numeric_limits<double>::infinity();
  int axis = 0;
  double sign = 1.0;
};

BoxHit intersect_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h) noexcept {
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  BoxHit hit;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (std::abs(o[a]) > h[a]) return {};
      continue;
    }
    double t0 = (-h[a] - o[a]) / d[a];
    double t1 = (h[a] - o[a]) / d[a];
    double entry_sign = -1.0;  // entering through the -h face
    if (t0 > t1) {
      std::swap(t0, t1);
      entry_sign = 1.0;
    }
    if (t0 > t_near) {
      t_near = t0;
      hit.axis = a;
      hit.sign = entry_sign;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return {};
  }
  if (t_far < 0.0 || t_near < 0.0) return {};  // behind, or the origin is inside
  hit.t = t_near;
  return hit;
}

// What a sample saw, for deciding which pixels straddle an edge.
enum Surface : std::uint8_t { kFloorLit = 0, kFloorShadow = 1, kBlockFace = 2 };  // + face index 0..5

class Scene {
 public:
  Scene(const SceneConfig& s, const BlockPose* pose) : s_(s), h_(s.block.half_extents_mm()) {
    light_ = s.light_dir_stage.normalized();
    T_cam_stage_ = camera_from_stage(s.camera_height_mm);
    T_stage_cam_ = T_cam_stage_.inverse();
    if (pose != nullptr) {
      has_block_ = true;
      T_stage_block_ = stage_from_block(*pose);
      T_block_stage_ = T_stage_block_.inverse();
      T_block_cam_ = T_block_stage_ * T_stage_cam_;
      light_block_ = T_block_stage_.linear() * light_;
    }
    floor_seed_ = hash_keys(s.texture_seed, kFloorStream);
    wood_seed_ = hash_keys(s.texture_seed, kWoodStream);
  }

  bool has_block() const noexcept { return has_block_; }

  // Linear radiance (albedo x shading, 0..1 per channel) seen through pixel (u, v).
  Eigen::Vector3d sample(double u, double v, std::uint8_t& surface) const noexcept {
    const Eigen::Vector2d n = s_.camera.normalised(u, v);
    const Eigen::Vector3d d_cam(n.x(), n.y(), 1.0);
    if (has_block_) {
      const Eigen::Vector3d o = T_block_cam_.translation();
      const Eigen::Vector3d d = T_block_cam_.linear() * d_cam;
      const BoxHit hit = intersect_box(o, d, h_);
      if (std::isfinite(hit.t)) {
        const int face = hit.axis * 2 + (hit.sign > 0 ? 1 : 0);
        surface = static_cast<std::uint8_t>(kBlockFace + face);
        return block_radiance(o + hit.t * d, hit.axis, hit.sign);
      }
    }
    // The floor is the stage plane z = 0, at camera depth h (the camera looks straight down).
    const Eigen::Vector3d p_stage = T_stage_cam_ * (s_.camera_height_mm * d_cam);
    bool shadow = false;
    if (has_block_) {
      const Eigen::Vector3d o = T_block_stage_ * p_stage;
      shadow = std::isfinite(intersect_box(o, light_block_, h_).t);
    }
    surface = shadow ? kFloorShadow : kFloorLit;
    const double blotch = 0.7 * value_noise(p_stage.x() / 9.0, p_stage.y() / 9.0, floor_seed_) +
                          0.3 * value_noise(p_stage.x() / 2.0, p_stage.y() / 2.0, floor_seed_ + 1);
    const double shade = s_.ambient + (shadow ? 0.0 : s_.diffuse * std::max(0.0, light_.z()));
    const double k = shade * (1.0 + s_.floor_texture * blotch);
    return {k * s_.floor_rgb[0], k * s_.floor_rgb[1], k * s_.floor_rgb[2]};
  }

  // The block's image extent (corners and their shadow on the floor), clipped, with a margin.
  void block_extent(int& u0, int& v0, int& u1, int& v1) const noexcept {
    double umin = 1e300, vmin = 1e300, umax = -1e300, vmax = -1e300;
    for (const Eigen::Vector3d& c : s_.block.corners_mm()) {
      const Eigen::Vector3d p = T_stage_block_ * c;
      const Eigen::Vector3d on_floor = p - (p.z() / light_.z()) * light_;  // its shadow point
      for (const Eigen::Vector3d& q : {p, on_floor}) {
        const Eigen::Vector2d px = s_.camera.project(T_cam_stage_ * q);
        umin = std::min(umin, px.x());
        umax = std::max(umax, px.x());
        vmin = std::min(vmin, px.y());
        vmax = std::max(vmax, px.y());
      }
    }
    constexpr double kMargin = 3.0;
    u0 = std::clamp(static_cast<int>(std::floor(umin - kMargin)), 0, s_.camera.width - 1);
    v0 = std::clamp(static_cast<int>(std::floor(vmin - kMargin)), 0, s_.camera.height - 1);
    u1 = std::clamp(static_cast<int>(std::ceil(umax + kMargin)), 0, s_.camera.width - 1);
    v1 = std::clamp(static_cast<int>(std::ceil(vmax + kMargin)), 0, s_.camera.height - 1);
  }

 private:
  // Wood: grain lines along the block's length, wavy by value noise; end grain darker.
  Eigen::Vector3d block_radiance(const Eigen::Vector3d& p, int axis, double sign) const noexcept {
    Eigen::Vector3d n_block = Eigen::Vector3d::Zero();
    n_block[axis] = sign;
    const double lambert = std::max(0.0, n_block.dot(light_block_));
    const double shade = s_.ambient + s_.diffuse * lambert;
    const double wave = 1.5 * value_noise(p.x() / 25.0, p.y() / 6.0 + p.z() / 6.0, wood_seed_);
    const double grain = std::sin(2.0 * kPi * (p.y() + 0.6 * p.z() + wave) / 1.8);
    const double fleck = value_noise(p.x() / 3.0, (p.y() + p.z()) / 0.8, wood_seed_ + 1);
    double albedo = 1.0 + s_.grain_contrast * (0.6 * grain + 0.4 * fleck);
    if (axis == 0) albedo *= 0.85;  // end grain
    const double k = shade * albedo;
    return {k * s_.wood_rgb[0], k * s_.wood_rgb[1], k * s_.wood_rgb[2]};
  }

  const SceneConfig& s_;
  Eigen::Vector3d h_;
  Eigen::Vector3d light_;
  Eigen::Vector3d light_block_ = Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d T_cam_stage_, T_stage_cam_;
  Eigen::Isometry3d T_stage_block_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_block_stage_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_block_cam_ = Eigen::Isometry3d::Identity();
  bool has_block_ = false;
  std::uint64_t floor_seed_ = 0, wood_seed_ = 0;
};

// Separable Gaussian blur of one float plane, kernel truncated at 3 sigma, edges clamped.
void gaussian_blur(std::vector<float>& plane, int w, int h, double sigma) {
  const int r = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<float> k(static_cast<std::size_t>(2 * r + 1));
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[static_cast<std::size_t>(i + r)] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (float& x : k) x = static_cast<float>(x / sum);
  std::vector<float> tmp(plane.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[static_cast<std::size_t>(i + r)] * plane[static_cast<std::size_t>(y * w + std::clamp(x + i, 0, w - 1))];
      tmp[static_cast<std::size_t>(y * w + x)] = acc;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[static_cast<std::size_t>(i + r)] * tmp[static_cast<std::size_t>(std::clamp(y + i, 0, h - 1) * w + x)];
      plane[static_cast<std::size_t>(y * w + x)] = acc;
    }
  }
}

float bilinear(const std::vector<float>& p, int w, int h, double x, double y) noexcept {
  x = std::clamp(x, 0.0, w - 1.0);
  y = std::clamp(y, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(x), w - 2);
  const int y0 = std::min(static_cast<int>(y), h - 2);
  const auto fx = static_cast<float>(x - x0);
  const auto fy = static_cast<float>(y - y0);
  auto at = [&](int xx, int yy) { return p[static_cast<std::size_t>(yy * w + xx)]; };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

// Linear motion blur: mean of samples spaced <= 0.5 px along the motion over its length.
void motion_blur(std::vector<float>& plane, int w, int h, double length_px, double angle_deg) {
  const int n = std::max(2, static_cast<int>(std::ceil(2.0 * length_px)) + 1);
  const double dx = std::cos(angle_deg * kPi / 180.0) * length_px;
  const double dy = std::sin(angle_deg * kPi / 180.0) * length_px;
  std::vector<float> out(plane.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc = 0;
      for (int i = 0; i < n; ++i) {
        const double f = static_cast<double>(i) / (n - 1) - 0.5;
        acc += bilinear(plane, w, h, x + f * dx, y + f * dy);
      }
      out[static_cast<std::size_t>(y * w + x)] = acc / static_cast<float>(n);
    }
  }
  plane.swap(out);
}

}  // namespace

std::array<Eigen::Vector2d, 8> project_block_corners(const SceneConfig& scene, const BlockPose& pose) noexcept {
  const Eigen::Isometry3d T_cam_block = camera_from_stage(scene.camera_height_mm) * stage_from_block(pose);
  std::array<Eigen::Vector2d, 8> px;
  const auto corners = scene.block.corners_mm();
  for (std::size_t i = 0; i < 8; ++i) px[i] = scene.camera.project(T_cam_block * corners[i]);
  return px;
}

namespace {

// Standard normal quantiles at (k + 0.5) / 65536 (bisection on Phi(x) = erfc(-x / sqrt 2) / 2):
// one 64-bit hash then gives four Gaussian draws, fast and identical on every platform.
const std::array<float, 65536>& normal_quantiles() {
  static const auto table = [] {
    std::array<float, 65536> t{};
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double p = (static_cast<double>(k) + 0.5) / 65536.0;
      double lo = -6.0, hi = 6.0;
      for (int i = 0; i < 48; ++i) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[k] = static_cast<float>(0.5 * (lo + hi));
    }
    return t;
  }();
  return table;
}

}  // namespace

BlockRenderer::BlockRenderer(const SceneConfig& scene) : scene_(scene) {
  const int w = scene.camera.width;
  const int h = scene.camera.height;
  const Scene empty(scene_, nullptr);
  for (auto& p : floor_) p.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f);
  std::uint8_t surface = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d c = empty.sample(x, y, surface);
      const auto i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      for (std::size_t ch = 0; ch < 3; ++ch) floor_[ch][i] = static_cast<float>(c[static_cast<Eigen::Index>(ch)]);
    }
  }
  for (auto& p : floor_) blur(p, w, h);
  (void)normal_quantiles();
}

void BlockRenderer::blur(std::vector<float>& plane, int w, int h) const {
  if (scene_.defocus_sigma_px > 0.0) gaussian_blur(plane, w, h, scene_.defocus_sigma_px);
  if (scene_.motion_blur_px > 0.0) motion_blur(plane, w, h, scene_.motion_blur_px, scene_.motion_angle_deg);
}

RgbImage BlockRenderer::render(const BlockPose* pose, std::uint64_t seed) const {
  const SceneConfig& s = scene_;
  const int w = s.camera.width;
  const int h = s.camera.height;
  std::array<std::vector<float>, 3> plane = floor_;  // the empty bin, already blurred
  if (pose != nullptr) {
    const Scene scene(s, pose);
    // The block and its shadow change pixels in `extent`; the blur spreads them by `m` more, and
    // reads `m` beyond that: render the doubly grown region, blur it, keep the singly grown one.
    int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
    scene.block_extent(u0, v0, u1, v1);
    const int m = static_cast<int>(std::ceil(3.0 * s.defocus_sigma_px + s.motion_blur_px)) + 2;
    const int ru0 = std::max(0, u0 - 2 * m), rv0 = std::max(0, v0 - 2 * m);
    const int ru1 = std::min(w - 1, u1 + 2 * m), rv1 = std::min(h - 1, v1 + 2 * m);
    const int rw = ru1 - ru0 + 1, rh = rv1 - rv0 + 1;
    std::array<std::vector<float>, 3> local;
    for (auto& p : local) p.assign(static_cast<std::size_t>(rw) * static_cast<std::size_t>(rh), 0.0f);
    std::vector<std::uint8_t> ids(static_cast<std::size_t>(rw) * static_cast<std::size_t>(rh));
    auto at = [&](int x, int y) { return static_cast<std::size_t>(y - rv0) * static_cast<std::size_t>(rw) + static_cast<std::size_t>(x - ru0); };
    auto put = [&](int x, int y, const Eigen::Vector3d& c) {
      for (std::size_t ch = 0; ch < 3; ++ch) local[ch][at(x, y)] = static_cast<float>(c[static_cast<Eigen::Index>(ch)]);
    };
    // 1. One sample per pixel at its centre (pixel (x, y) covers [x - 0.5, x + 0.5]).
    for (int y = rv0; y <= rv1; ++y) {
      for (int x = ru0; x <= ru1; ++x) put(x, y, scene.sample(x, y, ids[at(x, y)]));
    }
    // 2. Supersample every pixel whose 3 x 3 neighbourhood saw more than one surface (an edge
    //    of the block, of a face or of the shadow): anti-aliased edges.
    const int n = std::max(1, s.supersample);
    std::uint8_t surface = 0;
    for (int y = rv0; y <= rv1 && n > 1; ++y) {
      for (int x = ru0; x <= ru1; ++x) {
        const std::uint8_t id = ids[at(x, y)];
        bool edge = false;
        for (int dy = -1; dy <= 1 && !edge; ++dy) {
          for (int dx = -1; dx <= 1 && !edge; ++dx) edge = ids[at(std::clamp(x + dx, ru0, ru1), std::clamp(y + dy, rv0, rv1))] != id;
        }
        if (!edge) continue;
        Eigen::Vector3d acc = Eigen::Vector3d::Zero();
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) acc += scene.sample(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n, surface);
        }
        put(x, y, acc / (n * n));
      }
    }
    // 3. Optics (defocus, then motion) on the region, pasted back inside its blur margin.
    for (auto& p : local) blur(p, rw, rh);
    const int ku0 = std::max(0, u0 - m), kv0 = std::max(0, v0 - m);
    const int ku1 = std::min(w - 1, u1 + m), kv1 = std::min(h - 1, v1 + m);
    const int kx0 = ru0 == 0 ? 0 : ku0, ky0 = rv0 == 0 ? 0 : kv0;  // at the image border the
    const int kx1 = ru1 == w - 1 ? w - 1 : ku1, ky1 = rv1 == h - 1 ? h - 1 : kv1;  // region's clamp is the image's
    for (std::size_t ch = 0; ch < 3; ++ch) {
      for (int y = ky0; y <= ky1; ++y) {
        for (int x = kx0; x <= kx1; ++x) {
          plane[ch][static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = local[ch][at(x, y)];
        }
      }
    }
  }
  // 4. Sensor: gain, Gaussian noise (four draws per hash from the quantile table), 8 bits.
  const std::array<float, 65536>& q = normal_quantiles();
  RgbImage img;
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  const auto gain = static_cast<float>(255.0 * s.exposure);
  const auto sigma = static_cast<float>(s.noise_sigma_dn);
  for (int y = 0; y < h; ++y) {
    std::uint64_t counter = hash_keys(seed, kNoiseStream, static_cast<std::uint64_t>(y));
    std::uint64_t bits = 0;
    int left = 0;
    for (int x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      for (std::size_t ch = 0; ch < 3; ++ch) {
        if (left == 0) {
          bits = mix64(counter++);
          left = 4;
        }
        const float z = q[static_cast<std::size_t>(bits & 0xFFFFU)];
        bits >>= 16U;
        --left;
        const float dn = gain * plane[ch][i] + sigma * z;
        img.rgb[i * 3 + ch] = static_cast<std::uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
      }
    }
  }
  return img;
}

RgbImage render_block_image(const SceneConfig& scene, const BlockPose* pose, std::uint64_t seed) {
  return BlockRenderer(scene).render(pose, seed);
}

}  // namespace edgepose::binpick_sim
