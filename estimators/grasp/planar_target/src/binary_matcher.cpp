// SPDX-License-Identifier: Apache-2.0
// Hamming matching with ratio and cross checks (brute force and guided by a prediction).
#include "edgepose/est/planar_target/binary_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace edgepose::est::planar_target {

BinaryMatcher::BinaryMatcher(std::size_t max_train) {
  best_query_of_train_.resize(max_train);
  best_distance_of_train_.resize(max_train);
  cell_start_.resize(kMaxCells + 1);
  cell_of_.resize(max_train);
  order_.resize(max_train);
}

namespace {
// Without a popcount instruction in the baseline ISA (plain x86-64), GCC's builtin is a library
// call; the SWAR count (Hacker's Delight, sec. 5-1) is several times faster there.
inline int popcount64(std::uint64_t x) noexcept {
#if defined(__POPCNT__) || defined(__aarch64__)
  return __builtin_popcountll(x);
#else
  x = x - ((x >> 1) & 0x5555555555555555ULL);
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
#endif
}
}  // namespace

namespace {
template <bool kHw>
[[gnu::always_inline]] inline int hamming_of(const std::uint8_t* a, const std::uint8_t* b) noexcept {
  int d = 0;
  for (int w = 0; w < 4; ++w) {  // 256 bits = 4 x 64
    std::uint64_t x = 0;
    std::uint64_t y = 0;
    std::memcpy(&x, a + 8 * w, 8);
    std::memcpy(&y, b + 8 * w, 8);
    d += kHw ? __builtin_popcountll(x ^ y) : popcount64(x ^ y);
  }
  return d;
}
#if defined(__x86_64__) && !defined(__POPCNT__)
// The guided matcher's per-candidate count, with the popcount instruction when the CPU has one
// (picked at run time, as the brute-force scan below).
[[gnu::target("popcnt")]] int hamming_hw(const std::uint8_t* a, const std::uint8_t* b) noexcept { return hamming_of<true>(a, b); }
int hamming_sw(const std::uint8_t* a, const std::uint8_t* b) noexcept { return hamming_of<false>(a, b); }
using Hamming = int (*)(const std::uint8_t*, const std::uint8_t*) noexcept;
const Hamming kHamming = __builtin_cpu_supports("popcnt") ? hamming_hw : hamming_sw;
#else
int kHamming(const std::uint8_t* a, const std::uint8_t* b) noexcept { return hamming_of<true>(a, b); }
#endif
}  // namespace

int BinaryMatcher::hamming(const std::uint8_t* a, const std::uint8_t* b) noexcept { return kHamming(a, b); }

namespace {
// One query row against every train row: best and second-best distance, and each train row's
// best query so far (the cross check). kHw: the popcount instruction (x86-64 needs the popcnt
// extension, picked at run time below; aarch64 always has one).
template <bool kHw>
[[gnu::always_inline]] inline void scan_row(const std::uint8_t* qd, const cv::Mat& train, int nt, int q, int& best,
                                            int& second, int& best_t, int* best_distance_of_train,
                                            int* best_query_of_train) noexcept {
  std::uint64_t a0, a1, a2, a3;
  std::memcpy(&a0, qd, 8);
  std::memcpy(&a1, qd + 8, 8);
  std::memcpy(&a2, qd + 16, 8);
  std::memcpy(&a3, qd + 24, 8);
  auto pc = [](std::uint64_t x) { return kHw ? __builtin_popcountll(x) : popcount64(x); };
  int b1 = best, b2 = second, bt = best_t;  // in registers, not through the references
  const std::uint8_t* row = train.data;
  const std::size_t step = train.step;
  for (int t = 0; t < nt; ++t, row += step) {
    std::uint64_t x0, x1, x2, x3;
    std::memcpy(&x0, row, 8);
    std::memcpy(&x1, row + 8, 8);
    std::memcpy(&x2, row + 16, 8);
    std::memcpy(&x3, row + 24, 8);
    const int d = pc(a0 ^ x0) + pc(a1 ^ x1) + pc(a2 ^ x2) + pc(a3 ^ x3);
    if (d < b1) {
      b2 = b1;
      b1 = d;
      bt = t;
    } else if (d < b2) {
      b2 = d;
    }
    if (d < best_distance_of_train[t]) {
      best_distance_of_train[t] = d;
      best_query_of_train[t] = q;
    }
  }
  best = b1;
  second = b2;
  best_t = bt;
}
#if defined(__x86_64__) && !defined(__POPCNT__)
[[gnu::target("popcnt")]] void scan_row_hw(const std::uint8_t* qd, const cv::Mat& train, int nt, int q, int& best,
                                           int& second, int& best_t, int* bd, int* bq) noexcept {
  scan_row<true>(qd, train, nt, q, best, second, best_t, bd, bq);
}
void scan_row_sw(const std::uint8_t* qd, const cv::Mat& train, int nt, int q, int& best, int& second, int& best_t,
                 int* bd, int* bq) noexcept {
  scan_row<false>(qd, train, nt, q, best, second, best_t, bd, bq);
}
using ScanRow = void (*)(const std::uint8_t*, const cv::Mat&, int, int, int&, int&, int&, int*, int*) noexcept;
const ScanRow kScanRow = __builtin_cpu_supports("popcnt") ? scan_row_hw : scan_row_sw;
#else
void kScanRow(const std::uint8_t* qd, const cv::Mat& train, int nt, int q, int& best, int& second, int& best_t,
              int* bd, int* bq) noexcept {
  scan_row<true>(qd, train, nt, q, best, second, best_t, bd, bq);
}
#endif
}  // namespace

void BinaryMatcher::match(const cv::Mat& query, const cv::Mat& train, const MatchConfig& config,
                          std::vector<Match>& out) noexcept {
  out.clear();
  const int nt = std::min(train.rows, static_cast<int>(best_query_of_train_.size()));
  if (query.cols != 32 || train.cols != 32 || nt == 0) return;
  constexpr int kNone = std::numeric_limits<int>::max();
  std::fill(best_distance_of_train_.begin(), best_distance_of_train_.begin() + nt, kNone);
  std::fill(best_query_of_train_.begin(), best_query_of_train_.begin() + nt, -1);
  for (int q = 0; q < query.rows; ++q) {
    int best = kNone;
    int second = kNone;
    int best_t = -1;
    kScanRow(query.ptr<std::uint8_t>(q), train, nt, q, best, second, best_t, best_distance_of_train_.data(),
             best_query_of_train_.data());
    if (best_t < 0 || best > config.max_distance_bits) continue;
    if (second != kNone && static_cast<float>(best) >= config.ratio * static_cast<float>(second)) continue;
    if (out.size() < out.capacity()) out.push_back({q, best_t, best});
  }
  if (config.cross_check) {
    std::erase_if(out, [&](const Match& m) { return best_query_of_train_[m.train] != m.query; });
  }
}

void BinaryMatcher::match_guided(const cv::Mat& query, std::span<const cv::Point2f> predicted, const cv::Mat& train,
                                 std::span<const cv::KeyPoint> train_points, float radius_px,
                                 const MatchConfig& config, std::vector<Match>& out) noexcept {
  out.clear();
  const int nt = std::min(train.rows, static_cast<int>(train_points.size()));
  if (query.cols != 32 || train.cols != 32 || nt == 0) return;
  const float r2 = radius_px * radius_px;
  constexpr int kNone = std::numeric_limits<int>::max();
  // Train points in a grid of cells about `radius` wide (counting sort, no allocation): each
  // query visits the 2 x 2 or 3 x 3 cells its disc reaches. (A row band sorted by y scanned ~20x
  // more candidates than fall in the disc: perf, orb tracking.)
  const int n = std::min(nt, static_cast<int>(order_.size()));
  float x0 = std::numeric_limits<float>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int t = 0; t < n; ++t) {
    const cv::Point2f pt = train_points[static_cast<std::size_t>(t)].pt;
    x0 = std::min(x0, pt.x); y0 = std::min(y0, pt.y); x1 = std::max(x1, pt.x); y1 = std::max(y1, pt.y);
  }
  if (!(x1 >= x0) || !(y1 >= y0) || x1 - x0 > 1e6f || y1 - y0 > 1e6f) return;
  float cell = std::max(1.0f, radius_px);
  int gw = 0, gh = 0;
  for (;;) {
    gw = static_cast<int>((x1 - x0) / cell) + 1;
    gh = static_cast<int>((y1 - y0) / cell) + 1;
    if (static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh) <= kMaxCells) break;
    cell *= 2.0f;
  }
  const int cells = gw * gh;
  std::fill(cell_start_.begin(), cell_start_.begin() + cells + 1, 0);
  for (int t = 0; t < n; ++t) {
    const cv::Point2f pt = train_points[static_cast<std::size_t>(t)].pt;
    const int c = static_cast<int>((pt.y - y0) / cell) * gw + static_cast<int>((pt.x - x0) / cell);
    cell_of_[static_cast<std::size_t>(t)] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (int c = 0; c < cells; ++c) cell_start_[static_cast<std::size_t>(c) + 1] += cell_start_[static_cast<std::size_t>(c)];
  for (int t = 0; t < n; ++t) {
    // Filled back to front so that each cell's range ends where the prefix sum says.
    const int c = cell_of_[static_cast<std::size_t>(t)];
    order_[static_cast<std::size_t>(cell_start_[static_cast<std::size_t>(c)]++)] = t;
  }
  for (int c = cells; c > 0; --c) cell_start_[static_cast<std::size_t>(c)] = cell_start_[static_cast<std::size_t>(c) - 1];
  cell_start_[0] = 0;
  const int nq = std::min(query.rows, static_cast<int>(predicted.size()));
  for (int q = 0; q < nq; ++q) {
    const cv::Point2f p = predicted[static_cast<std::size_t>(q)];
    // Parked (far off), not finite, or no train point within the radius of the box: none.
    if (!(p.x >= x0 - radius_px && p.x <= x1 + radius_px && p.y >= y0 - radius_px && p.y <= y1 + radius_px)) continue;
    const int cx0 = std::max(0, static_cast<int>(std::floor((p.x - radius_px - x0) / cell)));
    const int cx1 = std::min(gw - 1, static_cast<int>((p.x + radius_px - x0) / cell));
    const int cy0 = std::max(0, static_cast<int>(std::floor((p.y - radius_px - y0) / cell)));
    const int cy1 = std::min(gh - 1, static_cast<int>((p.y + radius_px - y0) / cell));
    const std::uint8_t* qd = query.ptr<std::uint8_t>(q);
    int best = kNone;
    int second = kNone;
    int best_t = -1;
    for (int cy = cy0; cy <= cy1; ++cy) {
      const int* first = order_.data() + cell_start_[static_cast<std::size_t>(cy * gw + cx0)];
      const int* last = order_.data() + cell_start_[static_cast<std::size_t>(cy * gw + cx1) + 1];
      for (const int* it = first; it != last; ++it) {
        const int t = *it;
        const cv::Point2f d = train_points[static_cast<std::size_t>(t)].pt - p;
        if (d.x * d.x + d.y * d.y > r2) continue;
        const int h = hamming(qd, train.ptr<std::uint8_t>(t));
        if (h < best) {
          second = best;
          best = h;
          best_t = t;
        } else if (h < second) {
          second = h;
        }
      }
    }
    if (best_t < 0 || best > config.max_distance_bits) continue;
    if (second != kNone && static_cast<float>(best) >= config.ratio * static_cast<float>(second)) continue;
    if (out.size() < out.capacity()) out.push_back({q, best_t, best});
  }
  // One match per image point: the template holds the same spot several times (pyramid levels,
  // tilted views), and a point counted twice would inflate the inliers and the pose's
  // confidence. The closest descriptor keeps it.
  const int nb = std::min(nt, static_cast<int>(best_distance_of_train_.size()));
  std::fill(best_distance_of_train_.begin(), best_distance_of_train_.begin() + nb, kNone);
  std::fill(best_query_of_train_.begin(), best_query_of_train_.begin() + nb, -1);
  for (const Match& m : out) {
    if (m.train < nb && m.distance < best_distance_of_train_[static_cast<std::size_t>(m.train)]) {
      best_distance_of_train_[static_cast<std::size_t>(m.train)] = m.distance;
      best_query_of_train_[static_cast<std::size_t>(m.train)] = m.query;
    }
  }
  std::erase_if(out, [&](const Match& m) { return m.train >= nb || best_query_of_train_[static_cast<std::size_t>(m.train)] != m.query; });
}

}  // namespace edgepose::est::planar_target
