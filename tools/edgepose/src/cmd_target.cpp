// SPDX-License-Identifier: Apache-2.0
// edgepose target locate: pose of a known planar target (template image + metric size) in images.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "json_line.hpp"

#if defined(EDGEPOSE_HAVE_PLANAR_TARGET)
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/camera_intrinsics.hpp"
#include "edgepose/est/planar_target/planar_target.hpp"
#endif

namespace edgepose::tools {

namespace {

constexpr const char* kUsage =
    "usage: edgepose target locate --template T.png --target-size-m W H --camera K.yaml IMAGE...\n"
    "                              [--detector orb|fast-hessian] [--colour grey|invariant]\n"
    "                              [--deblur off|rl|wiener] [--no-tracking] [--no-dense] [--json]\n\n"
    "Finds the template (a flat textured target of W x H metres, the template's full extent) in each\n"
    "image and prints its pose. K.yaml is OpenCV FileStorage YAML (camera_matrix,\n"
    "distortion_coefficients, image_width, image_height); every image must have that size.\n"
    "--json: one line per image: {\"image\", \"found\", \"T\" (4x4 camera-from-target, m, row-major;\n"
    "target origin at the template centre, x right, y down, z into the target), \"inliers\",\n"
    "\"reproj_px\", \"ms\", \"status\", \"dense\"}: status ok, or degenerate when the tilt is ambiguous (a small\n"
    "or far target: trust the position only); found false gives \"T\": null. Images are a sequence: after a find,\n"
    "the next image is searched around the last pose first (--no-tracking: every image from scratch).\n"
    "--colour invariant: detect on the Gaussian colour model's E and E_lambda/E channels (colour\n"
    "images), so regions of equal grey but different colour stay distinct; default grey.\n"
    "--deblur rl: estimate the defocus blur of each search window and, when it exceeds 1.2 px,\n"
    "Richardson-Lucy deconvolve it before detection; --deblur wiener: estimate a linear motion\n"
    "blur (cepstrum) or else the defocus, and Wiener-deconvolve; both skip sharp images; default off.\n"
    "The keypoint homography is refined photometrically (all the target's pixels, at the template\n"
    "level matching its size) and the pose solved from it when that lowers the photometric error\n"
    "(\"dense\": true); --no-dense: keypoints only. Keypoints are undistorted (K.yaml) before the fit.\n"
    "Bad arguments, an unreadable or featureless template, a missing K.yaml or an image of the\n"
    "wrong size or format: one line, exit 2.";

int usage_error(const std::string& what) {
  std::fprintf(stderr, "edgepose target locate: %s (edgepose target locate --help)\n", what.c_str());
  return kExitUsage;
}

struct LocateArgs {
  std::string template_path;
  double width_m = 0.0;
  double height_m = 0.0;
  std::string camera_path;
  std::string detector = "orb";
  std::string colour = "grey";
  std::string deblur = "off";
  bool json = false;
  bool tracking = true;
  bool dense = true;
  bool help = false;
  std::vector<std::string> images;
};

bool parse_metres(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0' && out > 0.0 && out < 1e3;
}

// Returns an empty string when the command line is well formed, else the one-line problem.
std::string parse(int argc, char** argv, LocateArgs& a) {
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (arg == "--help" || arg == "-h") {
      a.help = true;
    } else if (arg == "--json") {
      a.json = true;
    } else if (arg == "--no-tracking") {
      a.tracking = false;
    } else if (arg == "--no-dense") {
      a.dense = false;
    } else if (arg == "--template" || arg == "--camera" || arg == "--detector" || arg == "--colour" ||
               arg == "--deblur") {
      const char* v = value();
      if (v == nullptr) return arg + " needs a value";
      (arg == "--template" ? a.template_path : arg == "--camera" ? a.camera_path : arg == "--detector" ? a.detector
                                                                                            : arg == "--colour" ? a.colour : a.deblur) = v;
    } else if (arg == "--target-size-m") {
      if (i + 2 >= argc) return "--target-size-m needs two values: W H (metres)";
      if (!parse_metres(argv[i + 1], a.width_m) || !parse_metres(argv[i + 2], a.height_m)) {
        return std::string("--target-size-m: '") + argv[i + 1] + " " + argv[i + 2] + "' is not two sizes > 0 m";
      }
      i += 2;
    } else if (arg.size() > 1 && arg[0] == '-') {
      return "unknown option '" + arg + "'";
    } else {
      a.images.push_back(arg);
    }
  }
  if (a.help) return {};
  if (a.template_path.empty()) return "--template is required";
  if (a.width_m <= 0.0) return "--target-size-m W H is required";
  if (a.camera_path.empty()) return "--camera K.yaml is required";
  if (a.detector != "fast-hessian" && a.detector != "orb") return "--detector must be fast-hessian or orb, not '" + a.detector + "'";
  if (a.colour != "grey" && a.colour != "invariant") return "--colour must be grey or invariant, not '" + a.colour + "'";
  if (a.deblur != "off" && a.deblur != "rl" && a.deblur != "wiener") {
    return "--deblur must be off, rl or wiener, not '" + a.deblur + "'";
  }
  if (a.images.empty()) return "expected at least one IMAGE";
  return {};
}

#if defined(EDGEPOSE_HAVE_PLANAR_TARGET)
namespace pt = est::planar_target;

// 8-bit grey or BGR (alpha dropped); anything else is a format error.
std::string read_image(const std::string& path, cv::Mat& out) {
  try {
    cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (img.empty()) return path + ": cannot read as an image (missing, or not PNG/JPEG/PNM/...)";
    if (img.depth() != CV_8U) return path + ": unsupported pixel format (need 8-bit grey or colour)";
    if (img.channels() == 4) {
      cv::Mat bgr;
      cv::cvtColor(img, bgr, cv::COLOR_BGRA2BGR);
      img = bgr;
    }
    if (img.channels() != 1 && img.channels() != 3) return path + ": unsupported channel count";
    out = img;
  } catch (const cv::Exception& e) {
    return path + ": " + e.msg;
  }
  return {};
}

std::string pose_json(const Eigen::Matrix4d& T) {
  std::string s = "[";
  char buf[32];
  for (int r = 0; r < 4; ++r) {
    s += r ? ", [" : "[";
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, "%s%.9g", c ? ", " : "", T(r, c));
      s += buf;
    }
    s += "]";
  }
  return s + "]";
}

int locate(const LocateArgs& a) {
  auto camera = pt::read_camera_intrinsics(a.camera_path.c_str());
  if (!camera) return usage_error(std::string(camera.error().message()));
  cv::Mat tmpl;
  if (auto e = read_image(a.template_path, tmpl); !e.empty()) return usage_error("--template " + e);
  pt::PlanarTargetLocator::Config config;
  config.detector = a.detector == "orb" ? pt::Detector::orb : pt::Detector::fast_hessian;
  config.tracking = a.tracking;
  config.dense.enabled = a.dense;
  if (a.colour == "invariant") config.preprocess.colour = pt::ColourModel::geusebroek_e;
  if (a.deblur == "rl") config.preprocess.deblur = pt::Deblur::richardson_lucy;
  if (a.deblur == "wiener") config.preprocess.deblur = pt::Deblur::wiener;
  pt::PlanarTargetLocator::Capacity capacity;
  capacity.max_width = std::max({camera->width, tmpl.cols, 64});
  capacity.max_height = std::max({camera->height, tmpl.rows, 64});
  pt::PlanarTargetLocator locator(config, capacity);
  if (auto s = locator.configure_template(tmpl); !s) {
    return usage_error(a.template_path + ": " + std::string(s.error().message()));
  }
  if (auto s = locator.configure_target(a.width_m, a.height_m, *camera); !s) {
    return usage_error(std::string(s.error().message()));
  }
  for (const std::string& path : a.images) {
    cv::Mat img;
    if (auto e = read_image(path, img); !e.empty()) return usage_error(e);
    if (img.cols != camera->width || img.rows != camera->height) {
      return usage_error(path + ": image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + ", " +
                         a.camera_path + " is for " + std::to_string(camera->width) + "x" + std::to_string(camera->height));
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto r = locator.locate(img);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!r) return usage_error(path + ": " + std::string(r.error().message()));
    if (a.json) {
      JsonLine j;
      j.add("image", path).add("found", r->found).add("status", core::to_string(r->status)).add_raw("T", r->found ? pose_json(r->T_cam_target) : "null")
          .add("inliers", static_cast<std::uint64_t>(r->homography.inliers))
          .add_raw("reproj_px", r->found ? std::to_string(r->reproj_px) : "null")
          .add("ms", ms).add("tracked", r->homography.tracked).add("dense", r->dense_refined);
      if (a.deblur != "off") j.add("blur_sigma_px", static_cast<double>(r->homography.blur_sigma_px)).add("deblurred", r->homography.deblurred);
      if (a.deblur == "wiener") j.add("motion_blur_px", static_cast<double>(r->homography.motion_blur_px));
      std::puts(j.str().c_str());
    } else if (r->found) {
      const auto& T = r->T_cam_target;
      std::printf("%s: found, t = [%.4f, %.4f, %.4f] m, %d inliers, reproj %.2f px, %s, %.1f ms\n", path.c_str(), T(0, 3),
                  T(1, 3), T(2, 3), r->homography.inliers, r->reproj_px, r->homography.tracked ? "tracked" : "search", ms);
    } else {
      std::printf("%s: target not found (%d matches, %d inliers), %.1f ms\n", path.c_str(), r->homography.matches,
                  r->homography.inliers, ms);
    }
    std::fflush(stdout);
  }
  return kExitOk;
}
#endif

}  // namespace

int cmd_target(int argc, char** argv) {
  if (argc < 3 || std::strcmp(argv[2], "--help") == 0 || std::strcmp(argv[2], "-h") == 0) {
    std::puts(kUsage);
    return argc < 3 ? kExitUsage : kExitOk;
  }
  if (std::strcmp(argv[2], "locate") != 0) return usage_error(std::string("unknown subcommand '") + argv[2] + "' (locate)");
  LocateArgs a;
  if (auto e = parse(argc, argv, a); !e.empty()) return usage_error(e);
  if (a.help) {
    std::puts(kUsage);
    return kExitOk;
  }
#if defined(EDGEPOSE_HAVE_PLANAR_TARGET)
  return locate(a);
#else
  return usage_error("not built: this edgepose has no OpenCV features2d/calib3d/imgcodecs");
#endif
}

}  // namespace edgepose::tools
