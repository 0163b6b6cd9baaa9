// SPDX-License-Identifier: Apache-2.0
// Block segmentation, side lines, corners and the paper's variables
// (docs/bin-picking-regression.md, "Image variables").
#include "edgepose/est/bin_picking/block_features.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace edgepose::est::binpick {

namespace {

constexpr const char* kWhere = "block_features";
constexpr double kDegPerRad = 57.29577951308232;

// Otsu (1979): the grey level maximising the between-class variance of the histogram; also
// the two class means, for the contrast test.
struct OtsuResult {
  int threshold = 0;  ///< foreground is grey > threshold
  double mean_below = 0, mean_above = 0;
};

OtsuResult otsu(const std::array<std::uint64_t, 256>& hist, int fixed) noexcept {
  double total = 0, sum = 0;
  for (int g = 0; g < 256; ++g) {
    total += static_cast<double>(hist[static_cast<std::size_t>(g)]);
    sum += g * static_cast<double>(hist[static_cast<std::size_t>(g)]);
  }
  OtsuResult r;
  double best = -1, w0 = 0, s0 = 0;
  for (int t = 0; t < 255; ++t) {
    w0 += static_cast<double>(hist[static_cast<std::size_t>(t)]);
    s0 += t * static_cast<double>(hist[static_cast<std::size_t>(t)]);
    const double w1 = total - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    const double m0 = s0 / w0, m1 = (sum - s0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if ((fixed < 0 && between > best) || t == fixed) {
      best = between;
      r = {t, m0, m1};
    }
  }
  return r;
}

// A side's least-squares line from its points' moments (total least squares: the principal axis).
struct SideMoments {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void add(double x, double y) noexcept {
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  void line(Eigen::Vector2d& point, Eigen::Vector2d& dir) const noexcept {
    point = {sx / n, sy / n};
    const double cxx = sxx / n - point.x() * point.x();
    const double cxy = sxy / n - point.x() * point.y();
    const double cyy = syy / n - point.y() * point.y();
    const double phi = 0.5 * std::atan2(2 * cxy, cxx - cyy);
    dir = {std::cos(phi), std::sin(phi)};
  }
};

Eigen::Vector2d intersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& d1, const Eigen::Vector2d& p2,
                          const Eigen::Vector2d& d2) noexcept {
  const double den = d1.x() * d2.y() - d1.y() * d2.x();
  const Eigen::Vector2d w = p2 - p1;
  const double t = (w.x() * d2.y() - w.y() * d2.x()) / den;
  return p1 + t * d1;
}

// Image direction -> angle in the stage convention (image v flipped: counter-clockwise seen
// with v up), degrees.
double stage_angle_deg(const Eigen::Vector2d& d) noexcept { return std::atan2(-d.y(), d.x()) * kDegPerRad; }

}  // namespace

const char* to_string(BlockOutcome o) noexcept {
  switch (o) {
    case BlockOutcome::found: return "found";
    case BlockOutcome::no_block: return "no_block";
    case BlockOutcome::several_blobs: return "several_blobs";
    case BlockOutcome::at_border: return "at_border";
  }
  return "?";
}

FeatureVector features_from_corners(const std::array<Eigen::Vector2d, 4>& p) noexcept {
  FeatureVector f{};
  // mS: area of the quadrilateral P1 P2 P3 P4 (shoelace); mX mY: its area centroid.
  double a2 = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& q = p[i];
    const Eigen::Vector2d& r = p[(i + 1) % 4];
    const double cross = q.x() * r.y() - r.x() * q.y();
    a2 += cross;
    cx += (q.x() + r.x()) * cross;
    cy += (q.y() + r.y()) * cross;
  }
  f[0] = std::abs(a2) / 2;
  f[1] = cx / (3 * a2);
  f[2] = cy / (3 * a2);
  // mU: the long axis (from the middle of end P3 P4 to the middle of end P1 P2), stage convention.
  f[3] = stage_angle_deg((p[0] + p[1]) / 2 - (p[2] + p[3]) / 2);
  // Axis scale ratios: each end's width over the mean length (dV), each long side over the mean
  // width (dW). A tilt about the short axis (V) changes the two ends differently, about the long
  // axis (W) the two long sides.
  const double end_a = (p[0] - p[1]).norm(), end_b = (p[2] - p[3]).norm();
  const double side_left = (p[3] - p[0]).norm(), side_right = (p[1] - p[2]).norm();
  const double length = (side_left + side_right) / 2, width = (end_a + end_b) / 2;
  f[4] = end_a / length;
  f[5] = end_b / length;
  f[6] = side_left / width;
  f[7] = side_right / width;
  // Diagonal ratios: where the diagonals' crossing O (the image of the face centre under
  // perspective) divides each: |P1 O| / |O P3| and |P2 O| / |O P4|. Diagonal distances: |P1 P3|, |P2 P4|.
  const Eigen::Vector2d o = intersect(p[0], p[2] - p[0], p[1], p[3] - p[1]);
  f[8] = (o - p[0]).norm() / (p[2] - o).norm();
  f[9] = (o - p[1]).norm() / (p[3] - o).norm();
  f[10] = (p[2] - p[0]).norm();
  f[11] = (p[3] - p[1]).norm();
  return f;
}

core::Status BlockFeatureExtractor::configure(const BlockFeatureConfig& c) {
  if (c.image_width <= 0 || c.image_height <= 0) {
    return core::fail(core::make_error(core::Errc::invalid_config, kWhere, "image size %d x %d is not positive", c.image_width, c.image_height));
  }
  if (c.threshold < -1 || c.threshold > 254) return core::fail(core::make_error(core::Errc::invalid_config, kWhere, "threshold %d: want -1 (Otsu) or 0..254", c.threshold));
  if (!(c.min_area_px > 0) || !(c.max_area_fraction > 0 && c.max_area_fraction <= 1) || !(c.min_contrast >= 0) ||
      !(c.corner_exclusion >= 0 && c.corner_exclusion < 0.5)) {
    return core::fail(core::make_error(core::Errc::invalid_config, kWhere, "min_area_px > 0, max_area_fraction in (0, 1], min_contrast >= 0, corner_exclusion in [0, 0.5)"));
  }
  config_ = c;
  grey_.create(c.image_height, c.image_width, CV_8UC1);
  mask_.create(c.image_height, c.image_width, CV_8UC1);
  contours_.reserve(64);
  configured_ = true;
  return {};
}

core::Result<BlockFeatures> BlockFeatureExtractor::extract(const cv::Mat& image) noexcept {
  if (!configured_) return core::fail(core::make_error(core::Errc::invalid_state, kWhere, "extract before configure"));
  if (image.cols != config_.image_width || image.rows != config_.image_height || (image.type() != CV_8UC3 && image.type() != CV_8UC1)) {
    ++stats_.rejected_inputs;
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "image %d x %d (type %d), configured for %d x %d 8-bit grey or BGR",
                                       image.cols, image.rows, image.type(), config_.image_width, config_.image_height));
  }
  ++stats_.images;
  BlockFeatures out;
  try {
    // allocation boundary: none expected (grey_ and mask_ already have this size and type).
    if (image.type() == CV_8UC3) {
      cv::cvtColor(image, grey_, cv::COLOR_BGR2GRAY);
    } else {
      image.copyTo(grey_);
    }
    std::array<std::uint64_t, 256> hist{};
    for (int y = 0; y < grey_.rows; ++y) {
      const std::uint8_t* row = grey_.ptr<std::uint8_t>(y);
      for (int x = 0; x < grey_.cols; ++x) ++hist[row[x]];
    }
    const OtsuResult t = otsu(hist, config_.threshold);
    out.threshold = t.threshold;
    if (t.mean_above - t.mean_below < config_.min_contrast) {
      ++stats_.not_found;
      return out;  // a uniform image: nothing stands out from the floor
    }
    cv::threshold(grey_, mask_, t.threshold, 255, cv::THRESH_BINARY);
    // allocation boundary: findContours allocates the contour point lists.
    cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    const double max_area = config_.max_area_fraction * config_.image_width * config_.image_height;
    const std::vector<cv::Point>* blob = nullptr;
    for (const auto& c : contours_) {
      const double area = cv::contourArea(c);
      if (area >= config_.min_area_px && area <= max_area) {
        ++out.blobs;
        blob = &c;
        out.blob_area_px = area;
      }
    }
    if (out.blobs != 1) {
      out.outcome = out.blobs == 0 ? BlockOutcome::no_block : BlockOutcome::several_blobs;
      ++stats_.not_found;
      return out;
    }
    for (const cv::Point& q : *blob) {
      if (q.x <= 0 || q.y <= 0 || q.x >= config_.image_width - 1 || q.y >= config_.image_height - 1) {
        out.outcome = BlockOutcome::at_border;
        ++stats_.not_found;
        return out;
      }
    }
    // The minimum-area rectangle gives the axes; each contour point then belongs to the nearest
    // rectangle side, points near a corner excepted, and each side gets its own line.
    const cv::RotatedRect rect = cv::minAreaRect(*blob);
    const double rad = rect.angle / kDegPerRad;
    Eigen::Vector2d e(std::cos(rad), std::sin(rad));
    double half_len = rect.size.width / 2.0, half_wid = rect.size.height / 2.0;
    if (half_wid > half_len) {
      std::swap(half_len, half_wid);
      e = Eigen::Vector2d(-e.y(), e.x());
    }
    // Orient the long axis so that its stage-convention angle lies in [-90, 90).
    const double angle = stage_angle_deg(e);
    if (angle >= 90.0 || angle < -90.0) e = -e;
    const Eigen::Vector2d n(e.y(), -e.x());  // +90 deg from e, seen with v up
    const Eigen::Vector2d centre(rect.center.x, rect.center.y);
    const double excl = config_.corner_exclusion * 2.0 * half_wid;
    std::array<SideMoments, 4> side{};  // 0: end at +e, 1: long side at -n, 2: end at -e, 3: long side at +n
    for (const cv::Point& q : *blob) {
      const Eigen::Vector2d d = Eigen::Vector2d(q.x, q.y) - centre;
      const double a = d.dot(e), b = d.dot(n);
      const double dist[4] = {std::abs(a - half_len), std::abs(b + half_wid), std::abs(a + half_len), std::abs(b - half_wid)};
      int k = 0;
      for (int i = 1; i < 4; ++i) k = dist[i] < dist[k] ? i : k;
      const bool near_corner = (k % 2 == 0) ? std::abs(b) > half_wid - excl : std::abs(a) > half_len - excl;
      if (!near_corner) side[static_cast<std::size_t>(k)].add(d.x(), d.y());
    }
    std::array<Eigen::Vector2d, 4> lp, ld;
    for (std::size_t k = 0; k < 4; ++k) {
      if (side[k].n < 3) {
        ++stats_.not_found;
        return out;  // not a four-sided shape
      }
      side[k].line(lp[k], ld[k]);
    }
    // P1 = end(+e) x side(+n), P2 = end(+e) x side(-n), P3 = end(-e) x side(-n), P4 = end(-e) x side(+n).
    out.corners[0] = centre + intersect(lp[0], ld[0], lp[3], ld[3]);
    out.corners[1] = centre + intersect(lp[0], ld[0], lp[1], ld[1]);
    out.corners[2] = centre + intersect(lp[2], ld[2], lp[1], ld[1]);
    out.corners[3] = centre + intersect(lp[2], ld[2], lp[3], ld[3]);
    out.values = features_from_corners(out.corners);
    for (double v : out.values) {
      if (!std::isfinite(v)) {
        ++stats_.not_found;
        return out;
      }
    }
    out.outcome = BlockOutcome::found;
    ++stats_.found;
    return out;
  } catch (const cv::Exception& ex) {
    ++stats_.rejected_inputs;
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "OpenCV: %s", ex.what()));
  } catch (...) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "unexpected exception"));
  }
}

}  // namespace edgepose::est::binpick
