// SPDX-License-Identifier: Apache-2.0
// edgepose binpick locate: the block's pose in images, by a chosen method (a table of methods:
// regression here; model-based PnP adds its row). docs/bin-picking-regression.md, "locate".
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "edgepose/binpick_sim/cell_model.hpp"
#include "edgepose/est/bin_picking/block_features.hpp"
#include "edgepose/est/bin_picking/linear_pose_model.hpp"
#ifdef EDGEPOSE_HAVE_BINPICK_PNP
#include "edgepose/est/bin_picking/block_pose.hpp"
#include "edgepose/est/bin_picking/block_pose_frames.hpp"
#endif

namespace edgepose::tools {

namespace {

namespace bp = est::binpick;
using ordered_json = nlohmann::ordered_json;

constexpr const char* kUsage =
    "usage: edgepose binpick locate --method regression --model model.json --camera K.yaml\n"
    "                               [--cell cell.yaml] [--block-size-mm 144 20 6.5] IMAGE... [--json]\n"
    "       edgepose binpick locate --method pnp --camera K.yaml [--hand-eye HE.yaml]\n"
    "                               [--tilt-prior-deg 0] [--block-size-mm 144 20 6.5] IMAGE... [--json]\n\n"
    "Finds the block in each image and prints its pose. K.yaml is OpenCV FileStorage YAML (camera_matrix,\n"
    "distortion_coefficients, image_width, image_height); every image must have that size.\n"
    "regression: the paper's image variables into the model file's six equations (edgepose binpick train);\n"
    "xyzuvw is in the stage frame of the training labels (mm, Epson U/V/W degrees, U in [-90, 90)), or in the\n"
    "robot base frame with --cell and --hand-eye HE.yaml (T then base-from-block).\n"
    "T is built from xyzuvw: stage-from-block, or camera-from-block with --cell (a file with T_cam_stage_m,\n"
    "as edgepose binpick render writes).\n"
    "pnp: the block's top-face corners to sub-pixel accuracy, IPPE + refinement with a floor prior\n"
    "(docs/bin-picking-pnp.md); T is camera-from-block, or base-from-block with --hand-eye (HE.yaml: OpenCV\n"
    "FileStorage with a 4x4 T = T_base_cam in m; its base z is the floor's up direction); xyzuvw in that\n"
    "frame (U in (-90, 90]). --tilt-prior-deg: a floor prior, how far blocks tilt (1 sigma, deg; default 0: none).\n"
    "--json: one line per image: {\"image\", \"found\", \"status\" (regression: found, no_block, several_blobs,\n"
    "at_border; pnp: found, no_blob, no_edges, implausible, reprojection), \"xyzuvw\", \"T\" (4x4, m, row-major; null when not\n"
    "found), \"frame\", \"ms\"}. A missing K.yaml or model, an unreadable image or one of the wrong size:\n"
    "one line, exit 2.";

int usage_error(const std::string& what) {
  std::fprintf(stderr, "edgepose binpick locate: %s\n", what.c_str());
  return kExitUsage;
}

// The command line, for every method.
struct LocateOptions {
  std::string method;
  std::string model_path;
  std::string camera_path;
  std::string cell_path;
  std::string hand_eye_path;
  double tilt_prior_deg = -1.0;  ///< pnp: floor prior 1-sigma; < 0: the estimator's default
  std::array<double, 3> block_mm{144.0, 20.0, 6.5};
  bool json = false;
  bool help = false;
  std::vector<std::string> images;
};

// K.yaml, as OpenCV's calibration sample writes it.
struct Camera {
  cv::Matx33d K = cv::Matx33d::eye();
  cv::Mat distortion;
  int width = 0;
  int height = 0;
};

// One image's answer.
struct LocateResult {
  bool found = false;
  std::string status;
  bp::PoseXyzuvw xyzuvw{};
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  ///< m
};

// A configured method: image -> result, or a one-line error (stops the run).
using Locator = std::function<bool(const cv::Mat& image, LocateResult& out, std::string& error)>;
// Builds a method's locator from the options; false with `error` when it cannot. `frame` names
// the frame of T.
using LocatorFactory = std::function<bool(const LocateOptions&, const Camera&, Locator&, std::string& frame, std::string& error)>;

bool read_matrix_file(const std::string& path, const char* key, cv::Mat& out, std::string& error) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) {
      error = "cannot open " + path;
      return false;
    }
    fs[key] >> out;
    if (out.empty()) {
      error = path + ": no matrix '" + key + "'";
      return false;
    }
    out.convertTo(out, CV_64F);
  } catch (const cv::Exception&) {
    error = path + ": not an OpenCV FileStorage file";
    return false;
  }
  return true;
}

bool read_camera(const std::string& path, Camera& cam, std::string& error) {
  cv::Mat K;
  if (!read_matrix_file(path, "camera_matrix", K, error)) return false;
  if (K.rows != 3 || K.cols != 3 || !(K.at<double>(0, 0) > 0) || !(K.at<double>(1, 1) > 0)) {
    error = path + ": camera_matrix must be 3 x 3 with positive focal lengths";
    return false;
  }
  cam.K = cv::Matx33d(K);
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    fs["distortion_coefficients"] >> cam.distortion;
    cam.width = static_cast<int>(fs["image_width"].real());
    cam.height = static_cast<int>(fs["image_height"].real());
  } catch (const cv::Exception&) {
    error = path + ": unreadable";
    return false;
  }
  if (cam.width <= 0 || cam.height <= 0) {
    error = path + ": image_width and image_height must be positive";
    return false;
  }
  return true;
}

// --hand-eye: base-from-camera from HE.yaml into T_base_cam; `frame` becomes "base". True
// without the option (T_base_cam and frame untouched, in_base false).
bool read_base_from_camera(const LocateOptions& o, Eigen::Matrix4d& T_base_cam, bool& in_base, std::string& frame,
                           std::string& error) {
  in_base = false;
  if (o.hand_eye_path.empty()) return true;
#ifdef EDGEPOSE_HAVE_BINPICK_PNP
  auto he = bp::read_hand_eye(o.hand_eye_path.c_str());
  if (!he) {
    error = std::string(he.error().message());
    return false;
  }
  T_base_cam = *he;
  in_base = true;
  frame = "base";
  return true;
#else
  error = "--hand-eye is not built into this binary (it comes with the PnP estimator)";
  return false;
#endif
}

// The paper's method: image variables -> six linear equations (docs/bin-picking-regression.md).
bool make_regression_locator(const LocateOptions& o, const Camera& cam, Locator& locator, std::string& frame,
                             std::string& error) {
  if (o.model_path.empty()) {
    error = "--method regression needs --model model.json";
    return false;
  }
  if (!o.hand_eye_path.empty() && o.cell_path.empty()) {
    error = "--hand-eye with --method regression needs --cell cell.yaml (the camera-from-stage transform of the labels)";
    return false;
  }
  auto model = bp::LinearPoseModel::load(o.model_path);
  if (!model) {
    error = std::string(model.error().message());
    return false;
  }
  Eigen::Isometry3d T_cam_stage_mm = Eigen::Isometry3d::Identity();
  frame = "stage";
  if (!o.cell_path.empty()) {
    cv::Mat T;
    if (!read_matrix_file(o.cell_path, "T_cam_stage_m", T, error)) return false;
    if (T.rows != 4 || T.cols != 4) {
      error = o.cell_path + ": T_cam_stage_m must be 4 x 4";
      return false;
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T_cam_stage_mm.linear()(r, c) = T.at<double>(r, c);
      T_cam_stage_mm.translation()(r) = 1000.0 * T.at<double>(r, 3);
    }
    frame = "camera";
  }
  // With --hand-eye the camera-from-block pose goes on into the robot base frame, and xyzuvw
  // with it (Epson numbers of base-from-block), as the PnP method reports.
  bool in_base = false;
  Eigen::Matrix4d T_base_cam = Eigen::Matrix4d::Identity();
  if (!read_base_from_camera(o, T_base_cam, in_base, frame, error)) return false;
  auto extractor = std::make_shared<bp::BlockFeatureExtractor>();
  bp::BlockFeatureConfig config;
  config.image_width = cam.width;
  config.image_height = cam.height;
  if (auto ok = extractor->configure(config); !ok) {
    error = std::string(ok.error().message());
    return false;
  }
  auto shared_model = std::make_shared<bp::LinearPoseModel>(std::move(*model));
  locator = [extractor, shared_model, T_cam_stage_mm, in_base, T_base_cam](const cv::Mat& image, LocateResult& out,
                                                                            std::string& err) {
    auto f = extractor->extract(image);
    if (!f) {
      err = std::string(f.error().message());
      return false;
    }
    out.status = bp::to_string(f->outcome);
    if (!f->found()) return true;
    auto p = shared_model->predict(f->values);
    if (!p) {
      out.status = "invalid_features";
      return true;
    }
    binpick_sim::BlockPose pose{(*p)[0], (*p)[1], (*p)[2], (*p)[3], (*p)[4], (*p)[5]};
    pose = binpick_sim::canonical_pose(pose);
    out.xyzuvw = {pose.x_mm, pose.y_mm, pose.z_mm, pose.u_deg, pose.v_deg, pose.w_deg};
    Eigen::Matrix4d T = (T_cam_stage_mm * binpick_sim::stage_from_block(pose)).matrix();
    T.block<3, 1>(0, 3) /= 1000.0;
#ifdef EDGEPOSE_HAVE_BINPICK_PNP
    if (in_base) {
      T = T_base_cam * T;
      const std::array<double, 6> v = bp::to_xyzuvw_mm_deg(T);
      std::copy(v.begin(), v.end(), out.xyzuvw.begin());
    }
#endif
    out.T = T;
    out.found = true;
    return true;
  };
  return true;
}

#ifdef EDGEPOSE_HAVE_BINPICK_PNP
// The model-based method (docs/bin-picking-pnp.md): camera-from-block, or base-from-block.
bool make_pnp_locator(const LocateOptions& o, const Camera& cam, Locator& locator, std::string& frame, std::string& error) {
  if (!o.cell_path.empty()) {
    error = "--cell is for --method regression; pnp takes the robot's frame from --hand-eye HE.yaml";
    return false;
  }
  est::planar_target::CameraIntrinsics intr;
  intr.K = cam.K;
  if (!cam.distortion.empty()) cam.distortion.reshape(1, 1).convertTo(intr.distortion, CV_64F);
  intr.width = cam.width;
  intr.height = cam.height;
  bp::BlockPoseConfig config;
  config.block.length_m = o.block_mm[0] / 1000.0;
  config.block.width_m = o.block_mm[1] / 1000.0;
  config.block.height_m = o.block_mm[2] / 1000.0;
  if (o.tilt_prior_deg >= 0.0) config.tilt_prior_sigma_deg = o.tilt_prior_deg;
  bool in_base = false;
  Eigen::Matrix4d T_base_cam = Eigen::Matrix4d::Identity();
  frame = "camera";
  if (!read_base_from_camera(o, T_base_cam, in_base, frame, error)) return false;
  if (in_base) config.floor_up_cam = T_base_cam.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d::UnitZ();
  auto estimator = std::make_shared<bp::BlockPoseEstimator>(config, intr);
  locator = [estimator, in_base, T_base_cam](const cv::Mat& image, LocateResult& out, std::string& err) {
    auto r = estimator->locate(image);
    if (!r) {
      err = std::string(r.error().message());
      return false;
    }
    if (!r->found) {
      out.status = bp::to_string(r->miss);
      return true;
    }
    const bp::BlockPose pose = in_base ? bp::to_base_frame(*r, T_base_cam) : *r;
    const auto n = bp::to_xyzuvw_mm_deg(pose.T_parent_block);
    for (std::size_t i = 0; i < 6; ++i) out.xyzuvw[i] = n[i];
    out.T = pose.T_parent_block;
    out.status = "found";
    out.found = true;
    return true;
  };
  return true;
}
#endif

struct Method {
  const char* name;
  LocatorFactory make;
};

// The methods `--method` accepts.
const std::vector<Method>& methods() {
  static const std::vector<Method> kMethods = {
      {"regression", make_regression_locator},
#ifdef EDGEPOSE_HAVE_BINPICK_PNP
      {"pnp", make_pnp_locator},
#endif
  };
  return kMethods;
}

bool parse(int argc, char** argv, LocateOptions& o, std::string& error) {
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (arg == "--help" || arg == "-h") {
      o.help = true;
    } else if (arg == "--json") {
      o.json = true;
    } else if (arg == "--method" || arg == "--model" || arg == "--camera" || arg == "--cell") {
      const char* v = value();
      if (!v) {
        error = arg + " needs a value";
        return false;
      }
      (arg == "--method" ? o.method : arg == "--model" ? o.model_path : arg == "--camera" ? o.camera_path : o.cell_path) = v;
    } else if (arg == "--block-size-mm") {
      for (double& d : o.block_mm) {
        const char* v = value();
        char* end = nullptr;
        d = v ? std::strtod(v, &end) : 0.0;
        if (!v || *end != '\0' || !(d > 0 && d < 1e4)) {
          error = "--block-size-mm wants three positive lengths (mm)";
          return false;
        }
      }
    } else if (arg == "--tilt-prior-deg") {
      const char* v = value();
      char* end = nullptr;
      o.tilt_prior_deg = v ? std::strtod(v, &end) : -1.0;
      if (!v || *end != '\0' || !(o.tilt_prior_deg >= 0.0 && o.tilt_prior_deg <= 45.0)) {
        error = "--tilt-prior-deg wants an angle in 0 .. 45 (deg)";
        return false;
      }
    } else if (arg == "--hand-eye") {
      const char* v = value();
      if (!v) {
        error = arg + " needs a value";
        return false;
      }
      o.hand_eye_path = v;
    } else if (arg.size() > 1 && arg[0] == '-') {
      error = "unknown option " + arg;
      return false;
    } else {
      o.images.push_back(arg);
    }
  }
  return true;
}

std::string pose_json_T(const Eigen::Matrix4d& T) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows.dump();
}

}  // namespace

int cmd_binpick_locate(int argc, char** argv) {
  LocateOptions o;
  std::string error;
  if (!parse(argc, argv, o, error)) return usage_error(error + " (edgepose binpick locate --help)");
  if (o.help) {
    std::puts(kUsage);
    return kExitOk;
  }
  const Method* method = nullptr;
  std::string names;
  for (const Method& m : methods()) {
    names += names.empty() ? m.name : std::string(", ") + m.name;
    if (o.method == m.name) method = &m;
  }
  if (!method) return usage_error("--method must be one of: " + names);
  if (o.camera_path.empty()) return usage_error("--camera K.yaml is required");
  if (o.images.empty()) return usage_error("no IMAGE given");
  Camera cam;
  if (!read_camera(o.camera_path, cam, error)) return usage_error(error);
  Locator locator;
  std::string frame;
  if (!method->make(o, cam, locator, frame, error)) return usage_error(error);

  for (const std::string& path : o.images) {
    // allocation boundary: imread decodes into a fresh image (the CLI, not the board's runner).
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty()) return usage_error("cannot read image " + path + " (missing, truncated or not an image)");
    if (image.cols != cam.width || image.rows != cam.height) {
      return usage_error(path + " is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) + ", " +
                         o.camera_path + " says " + std::to_string(cam.width) + " x " + std::to_string(cam.height));
    }
    const auto t0 = std::chrono::steady_clock::now();
    LocateResult r;
    if (!locator(image, r, error)) return usage_error(path + ": " + error);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (o.json) {
      ordered_json j;
      j["image"] = path;
      j["found"] = r.found;
      j["status"] = r.status;
      j["xyzuvw"] = r.found ? ordered_json(std::vector<double>(r.xyzuvw.begin(), r.xyzuvw.end())) : ordered_json(nullptr);
      j["T"] = r.found ? ordered_json::parse(pose_json_T(r.T)) : ordered_json(nullptr);
      j["frame"] = frame;
      j["ms"] = ms;
      std::puts(j.dump().c_str());
    } else if (r.found) {
      std::printf("%s: X %.3f Y %.3f Z %.3f mm  U %.3f V %.3f W %.3f deg (%s frame, %.1f ms)\n", path.c_str(), r.xyzuvw[0],
                  r.xyzuvw[1], r.xyzuvw[2], r.xyzuvw[3], r.xyzuvw[4], r.xyzuvw[5], frame.c_str(), ms);
    } else {
      std::printf("%s: not found (%s)\n", path.c_str(), r.status.c_str());
    }
  }
  return kExitOk;
}

}  // namespace edgepose::tools
