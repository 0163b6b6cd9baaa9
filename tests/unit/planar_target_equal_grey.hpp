// SPDX-License-Identifier: Apache-2.0
/// A same-grey-different-colour test target: coloured shapes whose BT.601 luma is all 120.
#pragma once

#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

namespace edgepose::test {

// Shapes of random hue, each of luma 0.299 R + 0.587 G + 0.114 B = 120 (+-0.5): solve for G.
inline cv::Mat equal_grey_target(std::uint64_t seed) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  cv::RNG rng(seed);
  int drawn = 0;
  while (drawn < 400) {
    const double r = rng.uniform(0, 256), b = rng.uniform(0, 256);
    const double g = (120.0 - 0.299 * r - 0.114 * b) / 0.587;
    if (g < 0.0 || g > 255.0) continue;
    const cv::Scalar bgr(b, std::round(g), r);
    const cv::Point c(rng.uniform(0, 640), rng.uniform(0, 480));
    const int size = rng.uniform(4, 40);
    if (drawn % 2 == 0) {
      cv::circle(img, c, size, bgr, cv::FILLED);
    } else {
      cv::rectangle(img, cv::Rect(c, cv::Size(size, size * 2)), bgr, cv::FILLED);
    }
    ++drawn;
  }
  return img;
}

}  // namespace edgepose::test
