// SPDX-License-Identifier: Apache-2.0
// Rendered benchmark: graf1 as a 0.4 x 0.32 m target at known poses (0.5-4 m, tilt 0-60 deg,
// random roll and offset), through a 900 px pinhole at 1280 x 720, under five conditions (sharp,
// Gaussian blur 2.5 px, noise sigma 8, illumination change, 30 % occlusion). Success rate and
// median errors for plain OpenCV and for ours, side by side. The poses are set here (the truth).
// Label bench: it prints a table; the assertions only guard the harness.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <functional>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/planar_target.hpp"
#include "planar_target_bench_env.hpp"
#include "planar_target_equal_grey.hpp"
#include "planar_target_samples.hpp"

namespace pt = edgepose::est::planar_target;

namespace {

constexpr double kW = 0.40, kH = 0.32;
const cv::Matx33d kK(900, 0, 640, 0, 900, 360, 0, 0, 1);

struct Truth {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  double tilt_deg = 0.0;
};

struct Outcome {
  bool found = false;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  int inliers = 0;
  bool ambiguous = false;  ///< status degenerate: the tilt is flagged as ambiguous
  double ambiguity = 0.0, sigma_r_deg = 0.0, reproj = 0.0;
  bool dense = false;  ///< the photometric refinement was accepted
  double zncc = 0.0;   ///< its template / image correlation
};

enum class Condition { sharp, blur, motion, noise, light, occlusion, colour };
const char* name(Condition c) {
  switch (c) {
    case Condition::sharp: return "sharp";
    case Condition::blur: return "blur 2.5px";
    case Condition::motion: return "motion 9px";
    case Condition::colour: return "equal-grey colour";
    case Condition::noise: return "noise s=8";
    case Condition::light: return "light x0.5+ramp";
    case Condition::occlusion: return "occl 30%";
  }
  return "";
}

// Poses: 5 ranges x 4 tilts x 2 draws of tilt axis, roll and lateral offset (kept in view).
std::vector<Truth> bench_poses() {
  std::vector<Truth> poses;
  cv::RNG prng(2024);
  for (double d : {0.5, 1.0, 2.0, 3.0, 4.0}) {
    for (double tilt : {0.0, 30.0, 45.0, 60.0}) {
      for (int k = 0; k < 2; ++k) {
        const double ax = prng.uniform(0.0, 2.0 * M_PI);
        const Eigen::Vector3d axis(std::cos(ax), std::sin(ax), 0.0);
        Truth t;
        t.T.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(prng.uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(tilt * M_PI / 180.0, axis)).toRotationMatrix();
        t.T.topRightCorner<3, 1>() = Eigen::Vector3d(prng.uniform(-0.15, 0.15) * d, prng.uniform(-0.08, 0.08) * d, d);
        t.tilt_deg = tilt;
        poses.push_back(t);
      }
    }
  }
  return poses;
}

// Template pixel -> image pixel for a pose (the renderer's own mapping).
cv::Matx33d true_homography(const cv::Mat& tmpl, const Truth& truth) {
  const Eigen::Matrix4d& T = truth.T;
  const cv::Matx33d S(kW / tmpl.cols, 0, -0.5 * kW, 0, kH / tmpl.rows, -0.5 * kH, 0, 0, 1);
  const cv::Matx33d Rt(T(0, 0), T(0, 1), T(0, 3), T(1, 0), T(1, 1), T(1, 3), T(2, 0), T(2, 1), T(2, 3));
  return kK * Rt * S;
}

cv::Mat render(const cv::Mat& tmpl, const Truth& truth, Condition cond, cv::RNG& rng) {
  const Eigen::Matrix4d& T = truth.T;
  const cv::Matx33d S(kW / tmpl.cols, 0, -0.5 * kW, 0, kH / tmpl.rows, -0.5 * kH, 0, 0, 1);
  const cv::Matx33d Rt(T(0, 0), T(0, 1), T(0, 3), T(1, 0), T(1, 1), T(1, 3), T(2, 0), T(2, 1), T(2, 3));
  cv::Mat target = tmpl.clone();
  if (cond == Condition::occlusion) {  // a flat grey card over 30 % of the target's area
    const int w = static_cast<int>(tmpl.cols * 0.55), h = static_cast<int>(tmpl.rows * 0.55);
    const cv::Rect card(rng.uniform(0, tmpl.cols - w), rng.uniform(0, tmpl.rows - h), w, h);
    target(card).setTo(cv::Scalar::all(rng.uniform(40, 200)));
  }
  cv::Mat img(720, 1280, tmpl.type());  // grey, or BGR for the colour target
  rng.fill(img, cv::RNG::UNIFORM, 90, 150);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 6.0);  // a soft, unstructured background
  cv::warpPerspective(target, img, kK * Rt * S, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::Mat f;
  img.convertTo(f, CV_32F);
  if (cond == Condition::blur) cv::GaussianBlur(f, f, cv::Size(0, 0), 2.5);
  if (cond == Condition::motion) {
    // Linear motion blur, 9 px in a random direction: a box along the segment, sampled every
    // 1/8 px into a 13 x 13 kernel with bilinear weights, unit sum (built here, not by the code
    // under test).
    const double a = rng.uniform(0.0, M_PI);
    cv::Mat k = cv::Mat::zeros(13, 13, CV_32F);
    for (int i = 0; i < 72; ++i) {
      const double t = 9.0 * ((i + 0.5) / 72.0 - 0.5);
      const double x = 6.0 + t * std::cos(a), y = 6.0 + t * std::sin(a);
      const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
      k.at<float>(y0, x0) += (1 - fx) * (1 - fy) / 72.0f;
      k.at<float>(y0, x0 + 1) += fx * (1 - fy) / 72.0f;
      k.at<float>(y0 + 1, x0) += (1 - fx) * fy / 72.0f;
      k.at<float>(y0 + 1, x0 + 1) += fx * fy / 72.0f;
    }
    cv::filter2D(f, f, -1, k);
  }
  if (cond == Condition::light) {  // half the light, plus a left-to-right ramp of +60 grey levels
    const int ch = f.channels();
    for (int y = 0; y < f.rows; ++y) {
      float* row = f.ptr<float>(y);
      for (int x = 0; x < f.cols * ch; ++x) row[x] = 0.5f * row[x] + 60.0f * static_cast<float>(x / ch) / static_cast<float>(f.cols);
    }
  }
  cv::Mat n(f.size(), f.type());
  rng.fill(n, cv::RNG::NORMAL, 0, cond == Condition::noise ? 8.0 : 2.0);
  f += n;
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

// Plain OpenCV: ORB 1000, cross-checked BF Hamming, RANSAC 3 px, IPPE on the inliers.
struct PlainOpenCv {
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> kt;
  cv::Mat dt;
  cv::Size size;
  explicit PlainOpenCv(const cv::Mat& tmpl) : size(tmpl.size()) { orb->detectAndCompute(tmpl, cv::noArray(), kt, dt); }
  Outcome operator()(const cv::Mat& img) {
    Outcome o;
    std::vector<cv::KeyPoint> ki;
    cv::Mat di;
    orb->detectAndCompute(img, cv::noArray(), ki, di);
    if (di.empty()) return o;
    std::vector<cv::DMatch> m;
    cv::BFMatcher(cv::NORM_HAMMING, true).match(dt, di, m);
    std::vector<cv::Point2f> p1, p2;
    for (const auto& x : m) {
      p1.push_back(kt[static_cast<std::size_t>(x.queryIdx)].pt);
      p2.push_back(ki[static_cast<std::size_t>(x.trainIdx)].pt);
    }
    if (p1.size() < 4) return o;
    std::vector<unsigned char> mask;
    if (cv::findHomography(p1, p2, cv::RANSAC, 3.0, mask).empty()) return o;
    std::vector<cv::Point3f> obj;
    std::vector<cv::Point2f> q;
    for (std::size_t k = 0; k < p1.size(); ++k) {
      if (!mask[k]) continue;
      obj.emplace_back(static_cast<float>((p1[k].x - 0.5 * size.width) * kW / size.width),
                       static_cast<float>((p1[k].y - 0.5 * size.height) * kH / size.height), 0.0f);
      q.push_back(p2[k]);
    }
    if (obj.size() < 10) return o;
    cv::Mat rv, tv;
    if (!cv::solvePnP(obj, q, kK, cv::noArray(), rv, tv, false, cv::SOLVEPNP_IPPE)) return o;
    cv::Matx33d R;
    cv::Rodrigues(rv, R);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) o.T(r, c) = R(r, c);
      o.T(r, 3) = tv.at<double>(r);
    }
    o.found = true;
    return o;
  }
};

struct Tally {
  int n = 0, correct = 0, precise = 0, wrong = 0, flagged = 0;
  std::vector<double> t_pct, r_deg, ms;
  std::array<int, 5> correct_at{}, precise_at{};  ///< by nominal range 0.5, 1, 2, 3, 4 m
  void add(const Truth& truth, const Outcome& o) {
    ++n;
    if (!o.found) return;
    const double range = truth.T.topRightCorner<3, 1>().norm();
    const double z = truth.T(2, 3);
    const std::size_t at = z < 0.75 ? 0 : z < 1.5 ? 1 : z < 2.5 ? 2 : z < 3.5 ? 3 : 4;
    const double t = 100.0 * (o.T.topRightCorner<3, 1>() - truth.T.topRightCorner<3, 1>()).norm() / range;
    const double r = Eigen::AngleAxisd(Eigen::Matrix3d(o.T.topLeftCorner<3, 3>().transpose() * truth.T.topLeftCorner<3, 3>()))
                         .angle() * 180.0 / M_PI;
    if (o.ambiguous) ++flagged;
    if ((t > 5.0 || r > 5.0) && o.ambiguous) return;  // reported as ambiguous: not acted on
    if (t > 5.0 || r > 5.0) {
      if (std::getenv("EDGEPOSE_BENCH_VERBOSE")) {
        std::printf("  wrong: range %.1f m, t err %.1f %%, R err %.1f deg, %d inliers, ambiguity %.2f, sigma_R %.2f deg, reproj %.2f, dense %d zncc %.2f\n",
                    range, t, r, o.inliers, o.ambiguity, o.sigma_r_deg, o.reproj, o.dense ? 1 : 0, o.zncc);
      }
      ++wrong;  // a pose, but a wrong one: worse than none
      return;
    }
    ++correct;
    ++correct_at[at];
    if (std::getenv("EDGEPOSE_BENCH_VERBOSE") && o.inliers > 0) {
      std::printf("  right: range %.1f m, R err %.1f deg, ambiguity %.2f, sigma_R %.2f deg, dense %d zncc %.2f\n", range, r, o.ambiguity,
                  o.sigma_r_deg, o.dense ? 1 : 0, o.zncc);
    }
    if (t <= 1.0 && r <= 1.0) {
      ++precise;
      ++precise_at[at];
    }
    t_pct.push_back(t);
    r_deg.push_back(r);
  }
  static double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
};

}  // namespace

TEST(PlanarTargetRenderedBench, SuccessAndErrorsByCondition) {
  const std::string dir = edgepose::test::opencv_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable ***";
  cv::setNumThreads(1);
  const cv::Mat tmpl = cv::imread(dir + "/graf1.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(tmpl.empty());
  pt::CameraIntrinsics cam;
  cam.K = kK;
  cam.width = 1280;
  cam.height = 720;

  const std::vector<Truth> poses = bench_poses();

  struct Method {
    const char* label;
    std::function<Outcome(const cv::Mat&)> run;
  };
  PlainOpenCv plain(tmpl);
  auto ours = [&](pt::Detector det, pt::Deblur deblur) {
    pt::PlanarTargetLocator::Config c;
    c.detector = det;
    c.tracking = false;  // every view is an independent first sighting
    c.preprocess.deblur = deblur;
    apply_env(c);
    auto loc = std::make_shared<pt::PlanarTargetLocator>(c, pt::PlanarTargetLocator::Capacity{});
    EXPECT_TRUE(loc->configure_template(tmpl).has_value());
    EXPECT_TRUE(loc->configure_target(kW, kH, cam).has_value());
    return [loc](const cv::Mat& img) {
      Outcome o;
      auto r = loc->locate(img);
      if (r && r->found) {
        o.found = true;
        o.T = r->T_cam_target;
        o.inliers = r->homography.inliers;
        o.ambiguous = r->status == edgepose::core::PoseStatus::degenerate;
        o.ambiguity = r->ambiguity_ratio;
        o.sigma_r_deg = std::sqrt(r->covariance.bottomRightCorner<3, 3>().trace()) * 180.0 / M_PI;
        o.reproj = r->reproj_px;
        o.dense = r->dense_refined;
        o.zncc = r->dense_zncc;
      }
      return o;
    };
  };
  std::vector<Method> methods = {
      {"plain OpenCV ORB+RANSAC", [&](const cv::Mat& img) { return plain(img); }},
      {"ours orb", ours(pt::Detector::orb, pt::Deblur::off)},
      {"ours fast-hessian", ours(pt::Detector::fast_hessian, pt::Deblur::off)},
      {"ours fast-hessian + RL", ours(pt::Detector::fast_hessian, pt::Deblur::richardson_lucy)},
      {"ours fast-hessian + Wiener", ours(pt::Detector::fast_hessian, pt::Deblur::wiener)},
      {"ours orb + RL", ours(pt::Detector::orb, pt::Deblur::richardson_lucy)},
      {"ours orb + Wiener", ours(pt::Detector::orb, pt::Deblur::wiener)},
  };
  // EDGEPOSE_BENCH_METHOD=text: only the methods whose label contains it (e.g. "ours orb").
  if (const char* keep = std::getenv("EDGEPOSE_BENCH_METHOD")) {
    std::erase_if(methods, [&](const Method& m) { return std::string(m.label).find(keep) == std::string::npos; });
  }
  std::printf("%zu poses per condition (0.5-4 m, tilt 0-60 deg); correct: t <= 5 %% and R <= 5 deg;"
              " precise: <= 1 %% and <= 1 deg; wrong: status ok but outside 5 %% / 5 deg; ambig: status degenerate (tilt ambiguous)\n", poses.size());
  std::printf("%-18s %-28s %8s %8s %6s %6s %9s %9s %7s\n", "condition", "method", "correct", "precise", "wrong", "ambig", "med t %",
              "med R deg", "med ms");
  const char* only = std::getenv("EDGEPOSE_BENCH_ONLY");  // e.g. "sharp": that condition alone
  for (Condition cond : {Condition::sharp, Condition::blur, Condition::motion, Condition::noise, Condition::light,
                         Condition::occlusion}) {
    if (only && std::string(only) != name(cond)) continue;
    std::vector<Tally> tallies(methods.size());
    cv::RNG rng(7);
    std::string by_pose;
    for (const Truth& truth : poses) {
      const cv::Mat img = render(tmpl, truth, cond, rng);
      for (std::size_t m = 0; m < methods.size(); ++m) {
        const int before = tallies[m].correct, wrong_before = tallies[m].wrong;
        const auto t0 = std::chrono::steady_clock::now();
        const Outcome o = methods[m].run(img);
        tallies[m].ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        tallies[m].add(truth, o);
        if (m == 0) by_pose += tallies[m].correct > before ? '+' : tallies[m].wrong > wrong_before ? 'X' : '.';
      }
    }
    if (std::getenv("EDGEPOSE_BENCH_VERBOSE")) std::printf("%s per pose (range-major, 8 per range): %s\n", methods.empty() ? "" : methods[0].label, by_pose.c_str());
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const Tally& t = tallies[m];
      std::printf("%-18s %-28s %7.0f%% %7.0f%% %6d %6d %9.2f %9.2f %7.1f\n", name(cond), methods[m].label, 100.0 * t.correct / t.n,
                  100.0 * t.precise / t.n, t.wrong, t.flagged, Tally::median(t.t_pct), Tally::median(t.r_deg), Tally::median(t.ms));
    }
    // Per range (8 views each at 0.5, 1, 2, 3, 4 m): correct / precise.
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const Tally& t = tallies[m];
      std::printf("%-18s %-28s by range 0.5/1/2/3/4 m: correct %d/%d/%d/%d/%d, precise %d/%d/%d/%d/%d\n", name(cond),
                  methods[m].label, t.correct_at[0], t.correct_at[1], t.correct_at[2], t.correct_at[3], t.correct_at[4],
                  t.precise_at[0], t.precise_at[1], t.precise_at[2], t.precise_at[3], t.precise_at[4]);
    }
    EXPECT_EQ(tallies[0].n, static_cast<int>(poses.size()));
  }

  // The same-grey-different-colour target (shapes of random hue, luma all 120), rendered in
  // colour: the grey pipeline refuses the template (too few features), the colour-invariant one
  // learns it. Same poses, sensor noise sigma 2 per channel.
  if (only && std::string(only) != name(Condition::colour)) return;
  const cv::Mat colour = edgepose::test::equal_grey_target(7);
  PlainOpenCv plain_colour(colour);
  auto colour_run = [&](pt::ColourModel model, pt::Detector det) -> std::function<Outcome(const cv::Mat&)> {
    pt::PlanarTargetLocator::Config c;
    c.detector = det;
    c.tracking = false;
    c.preprocess.colour = model;
    apply_env(c);
    auto loc = std::make_shared<pt::PlanarTargetLocator>(c, pt::PlanarTargetLocator::Capacity{});
    if (!loc->configure_template(colour).has_value()) return [](const cv::Mat&) { return Outcome{}; };  // refused
    EXPECT_TRUE(loc->configure_target(kW, kH, cam).has_value());
    return [loc](const cv::Mat& img) {
      Outcome o;
      auto r = loc->locate(img);
      if (r && r->found) {
        o.found = true;
        o.T = r->T_cam_target;
        o.ambiguous = r->status == edgepose::core::PoseStatus::degenerate;
      }
      return o;
    };
  };
  std::vector<Method> colour_methods = {
      {"plain OpenCV ORB+RANSAC", [&](const cv::Mat& img) { return plain_colour(img); }},
      {"ours fast-hessian grey", colour_run(pt::ColourModel::grey, pt::Detector::fast_hessian)},
      {"ours fast-hessian invariant", colour_run(pt::ColourModel::geusebroek_e, pt::Detector::fast_hessian)},
      {"ours orb grey", colour_run(pt::ColourModel::grey, pt::Detector::orb)},
      {"ours orb invariant", colour_run(pt::ColourModel::geusebroek_e, pt::Detector::orb)},
  };
  std::vector<Tally> tallies(colour_methods.size());
  cv::RNG rng(7);
  for (const Truth& truth : poses) {
    const cv::Mat img = render(colour, truth, Condition::colour, rng);
    for (std::size_t m = 0; m < colour_methods.size(); ++m) {
      const auto t0 = std::chrono::steady_clock::now();
      const Outcome o = colour_methods[m].run(img);
      tallies[m].ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      tallies[m].add(truth, o);
    }
  }
  for (std::size_t m = 0; m < colour_methods.size(); ++m) {
    const Tally& t = tallies[m];
    std::printf("%-18s %-28s %7.0f%% %7.0f%% %6d %6d %9.2f %9.2f %7.1f\n", name(Condition::colour), colour_methods[m].label,
                100.0 * t.correct / t.n, 100.0 * t.precise / t.n, t.wrong, t.flagged, Tally::median(t.t_pct),
                Tally::median(t.r_deg), Tally::median(t.ms));
  }
}

// Where far and steep views are lost (EDGEPOSE_BENCH_DIAG=1; skipped otherwise). For every sharp
// view it re-runs the locator's detection stages with the public parts (FastHessian, rBRIEF via
// cv::ORB::compute, the template pyramid as configure_template builds it) and counts, with the
// renderer's true homography: template features whose projection lies in the image ("vis"),
// those with an image keypoint within 2.5 px and 0.6-1.6x the projected size ("rep"eatable),
// those whose descriptor is within 80 bits there ("d80"), those whose nearest image descriptor
// is that keypoint ("nn"); then the locator's own matches, inliers and status.
TEST(PlanarTargetRenderedBench, DiagnoseStages) {
  if (!std::getenv("EDGEPOSE_BENCH_DIAG")) GTEST_SKIP() << "set EDGEPOSE_BENCH_DIAG=1";
  const std::string dir = edgepose::test::opencv_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable ***";
  cv::setNumThreads(1);
  const cv::Mat tmpl = cv::imread(dir + "/graf1.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(tmpl.empty());
  pt::CameraIntrinsics cam;
  cam.K = kK;
  cam.width = 1280;
  cam.height = 720;
  pt::PlanarTargetLocator::Config c;
  c.tracking = false;
  apply_env(c);
  pt::PlanarTargetLocator loc(c, {});
  ASSERT_TRUE(loc.configure_template(tmpl).has_value());
  ASSERT_TRUE(loc.configure_target(kW, kH, cam).has_value());

  pt::FastHessian fh(c.fast_hessian, 1920, 1080);
  auto orb = cv::ORB::create(2000, c.fast_hessian.orb_scale_factor, c.fast_hessian.orb_levels);
  // The locator's own template features; their level is read from the size (level 0 is the
  // finest: size <= 2x the smallest seen).
  const std::vector<cv::KeyPoint>& tk = loc.template_points();
  const cv::Mat& td = loc.template_descriptors();
  float min_size = 1e9f;
  for (const cv::KeyPoint& k : tk) min_size = std::min(min_size, k.size);
  std::vector<int> tlevel;
  for (const cv::KeyPoint& k : tk) tlevel.push_back(std::clamp(static_cast<int>(std::log2(k.size / min_size) * 0.5), 0, 3));
  std::printf("template: %zu features\n", tk.size());
  std::printf("%5s %5s %6s %6s | %5s %5s %5s %5s | %6s %6s %7s %s\n", "range", "tilt", "img_kp", "in_q", "vis", "rep",
              "d80", "nn", "match", "inl", "status", "rep by size class (x1 x4 x16 x64)");
  const std::vector<Truth> poses = bench_poses();
  cv::RNG rng(7);
  for (const Truth& truth : poses) {
    const cv::Mat img = render(tmpl, truth, Condition::sharp, rng);
    const cv::Matx33d H = true_homography(tmpl, truth);
    std::vector<cv::KeyPoint> ik;
    cv::Mat id;
    ASSERT_TRUE(fh.detect(img, ik).has_value());
    orb->compute(img, ik, id);
    std::vector<cv::Point2f> quad;
    for (cv::Point2f p : {cv::Point2f(0, 0), cv::Point2f(static_cast<float>(tmpl.cols), 0),
                          cv::Point2f(static_cast<float>(tmpl.cols), static_cast<float>(tmpl.rows)),
                          cv::Point2f(0, static_cast<float>(tmpl.rows))}) {
      const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
      quad.emplace_back(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
    }
    int in_quad = 0;
    for (const cv::KeyPoint& k : ik) in_quad += cv::pointPolygonTest(quad, k.pt, false) > 0 ? 1 : 0;
    int vis = 0, rep = 0, d80 = 0, nn = 0;
    std::array<int, 4> rep_level{};
    for (std::size_t t = 0; t < tk.size(); ++t) {
      const cv::Vec3d q = H * cv::Vec3d(tk[t].pt.x, tk[t].pt.y, 1.0);
      const cv::Point2f p(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
      if (p.x < 0 || p.y < 0 || p.x >= 1280 || p.y >= 720) continue;
      ++vis;
      // Local scale of H at the point: sqrt |det J|.
      const double w = q[2];
      const double j00 = (H(0, 0) - p.x * H(2, 0)) / w, j01 = (H(0, 1) - p.x * H(2, 1)) / w;
      const double j10 = (H(1, 0) - p.y * H(2, 0)) / w, j11 = (H(1, 1) - p.y * H(2, 1)) / w;
      const double scale = std::sqrt(std::abs(j00 * j11 - j01 * j10));
      const double want = tk[t].size * scale;
      int best = -1;
      double best_d2 = 2.5 * 2.5;
      for (std::size_t i = 0; i < ik.size(); ++i) {
        const cv::Point2f e = ik[i].pt - p;
        const double d2 = e.x * e.x + e.y * e.y;
        const double ratio = ik[i].size / want;
        if (d2 < best_d2 && ratio > 0.6 && ratio < 1.6) {
          best_d2 = d2;
          best = static_cast<int>(i);
        }
      }
      if (best < 0 || best >= id.rows) continue;
      ++rep;
      ++rep_level[static_cast<std::size_t>(tlevel[t])];
      const int dist = pt::BinaryMatcher::hamming(td.ptr<std::uint8_t>(static_cast<int>(t)), id.ptr<std::uint8_t>(best));
      if (dist <= 80) ++d80;
      int nn_i = -1, nn_d = 1 << 30;
      for (int i = 0; i < id.rows; ++i) {
        const int dd = pt::BinaryMatcher::hamming(td.ptr<std::uint8_t>(static_cast<int>(t)), id.ptr<std::uint8_t>(i));
        if (dd < nn_d) {
          nn_d = dd;
          nn_i = i;
        }
      }
      if (nn_i >= 0 && (ik[static_cast<std::size_t>(nn_i)].pt - p).dot(ik[static_cast<std::size_t>(nn_i)].pt - p) < 9.0f) ++nn;
    }
    auto r = loc.locate(img);
    const char* status = !r ? "error" : !r->found ? "miss" : r->status == edgepose::core::PoseStatus::degenerate ? "ambig" : "ok";
    double corner_err = -1.0;  // the locator's homography against the truth (even when it said miss)
    if (r) {
      corner_err = 0.0;
      for (std::size_t i = 0; i < 4; ++i) corner_err = std::max(corner_err, static_cast<double>(cv::norm(r->homography.corners_px[i] - quad[i])));
    }
    std::printf("%5.1f %5.0f %6zu %6d | %5d %5d %5d %5d | %6d %6d %7s %d/%d/%d/%d corner err %.1f px zncc %.2f\n", truth.T.topRightCorner<3, 1>().norm(),
                truth.tilt_deg, ik.size(), in_quad, vis, rep, d80, nn, r ? r->homography.matches : -1,
                r ? r->homography.inliers : -1, status, rep_level[0], rep_level[1], rep_level[2], rep_level[3],
                corner_err, r ? r->dense_zncc : 0.0);
  }
}
