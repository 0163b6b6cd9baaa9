// SPDX-License-Identifier: Apache-2.0
/// BinaryMatcher: Hamming matching of 256-bit rBRIEF descriptors, brute force with Lowe's ratio
/// test and a cross check, or guided (only candidates near a predicted position).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace edgepose::est::planar_target {

struct MatchConfig {
  float ratio = 0.8f;           ///< best < ratio x second best (Lowe, IJCV 2004, sec. 7.1)
  bool cross_check = true;      ///< the image descriptor's best template match is the same one
  int max_distance_bits = 80;   ///< of 256; larger distances never match
};

/// One correspondence: query (template) index, train (image) index, Hamming distance.
struct Match {
  int query = 0;
  int train = 0;
  int distance = 0;
};

/// Fixed-memory matcher: scratch sized at construction for `max_train` image descriptors.
class BinaryMatcher {
 public:
  explicit BinaryMatcher(std::size_t max_train);

  /// Every query row against every train row (CV_8UC1, 32 bytes a row). `out` is cleared and
  /// filled up to its capacity (the caller reserves it once).
  void match(const cv::Mat& query, const cv::Mat& train, const MatchConfig& config, std::vector<Match>& out) noexcept;

  /// Guided: query i only against train points within `radius_px` of predicted[i]; the ratio
  /// test runs among those candidates; no cross check (the window already disambiguates), but
  /// each train point keeps only its closest query (one match per image point).
  void match_guided(const cv::Mat& query, std::span<const cv::Point2f> predicted, const cv::Mat& train,
                    std::span<const cv::KeyPoint> train_points, float radius_px, const MatchConfig& config,
                    std::vector<Match>& out) noexcept;

  static int hamming(const std::uint8_t* a, const std::uint8_t* b) noexcept;

 private:
  std::vector<int> best_query_of_train_;
  std::vector<int> best_distance_of_train_;
  /// Guided matching's index: a grid of cells about `radius` px wide over the train points'
  /// bounding box, cell c's points are order_[cell_start_[c] .. cell_start_[c + 1]) (counting sort).
  static constexpr std::size_t kMaxCells = 1u << 16;
  std::vector<int> cell_start_;
  std::vector<int> cell_of_;
  std::vector<int> order_;
};

}  // namespace edgepose::est::planar_target
