// SPDX-License-Identifier: Apache-2.0
// edgepose calibrate camera | hand-eye: intrinsics from chessboard views (K.yaml) and the
// camera-to-robot transform from paired poses (HE.yaml). Formats in docs/calibration.md.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "json_line.hpp"

#if defined(EDGEPOSE_HAVE_CALIBRATE)
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "edgepose/calibrate/chessboard_calibration.hpp"
#include "edgepose/calibrate/hand_eye.hpp"
#include "edgepose/calibrate/hand_eye_file.hpp"
#include "edgepose/calibrate/pose_csv.hpp"
#endif

namespace edgepose::tools {

namespace {

constexpr const char* kUsage =
    "usage: edgepose calibrate camera --board-size CxR --square-mm S IMAGE... --out K.yaml [--json]\n"
    "                                 [--min-views N] [--fix-aspect-ratio FX/FY] [--zero-tangent]\n"
    "                                 [--fix-principal-point]\n"
    "       edgepose calibrate hand-eye --mode eye-in-hand|eye-to-hand --robot R.csv --target T.csv --out HE.yaml\n"
    "                                 [--method tsai|park|horaud|andreff|daniilidis] [--robot-world [--method shah|li]]\n"
    "                                 [--rotation CONV | --robot-rotation CONV --target-rotation CONV] [--angles deg|rad]\n"
    "                                 [--min-rotation-deg D] [--min-axis-angle-deg D] [--json]\n\n"
    "camera: finds a chessboard of C x R inner corners (9x6 for OpenCV's left01..14.jpg), squares of\n"
    "S mm, in every image and calibrates (cv::calibrateCamera; k1 k2 p1 p2 k3). Writes K.yaml as\n"
    "OpenCV's calibration sample does (camera_matrix, distortion_coefficients, image_width,\n"
    "image_height, avg_reprojection_error, per_view_reprojection_errors, ...). Images without the\n"
    "board are named and skipped; fewer than N usable views (default 5) is refused.\n"
    "hand-eye: R.csv is the flange pose in the robot base (T_base_gripper), T.csv the calibration\n"
    "target in the camera (T_cam_target), one pose per row, row i of each at the same stop:\n"
    "x,y,z (mm),r1,r2,r3[,r4] with the rotation in CONV (intrinsic_zyx = Epson U,V,W (default),\n"
    "fixed_xyz, intrinsic_zyz, rotation_vector, quaternion_wxyz), angles in degrees unless --angles\n"
    "rad; '#' lines and one header row are skipped. Solves AX = XB (cv::calibrateHandEye; default\n"
    "tsai) or, with --robot-world, AX = ZB (cv::calibrateRobotWorldHandEye; default shah).\n"
    "eye-in-hand (camera on the flange) gives T_gripper_cam; eye-to-hand (camera fixed, target on\n"
    "the flange) gives T_base_cam. HE.yaml holds the 4x4 T (metres) and the AX = XB residuals over\n"
    "all pose pairs. Fewer than 3 poses, rotations all below D deg (default 5) or all about one\n"
    "axis (within D deg, default 10) are refused.\n"
    "--json: one line with the result. Bad arguments, unreadable files, bad CSV rows (with the line\n"
    "number) and degenerate input: one line on stderr, exit 2.";

int usage_error(const char* sub, const std::string& what) {
  std::fprintf(stderr, "edgepose calibrate %s: %s (edgepose calibrate --help)\n", sub, what.c_str());
  return kExitUsage;
}

#if defined(EDGEPOSE_HAVE_CALIBRATE)

bool parse_double(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0' && out == out && out > -1e300 && out < 1e300;
}

std::string number_list(const double* v, std::size_t n) {
  std::string s = "[";
  char buf[32];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : "", v[i]);
    s += buf;
  }
  return s + "]";
}

std::string matrix_json(const Eigen::Matrix4d& M) {
  std::string s = "[";
  for (int r = 0; r < 4; ++r) {
    const double row[4] = {M(r, 0), M(r, 1), M(r, 2), M(r, 3)};
    s += (r ? ", " : "") + number_list(row, 4);
  }
  return s + "]";
}

// ---- camera -------------------------------------------------------------------------------------

int camera(int argc, char** argv) {
  constexpr const char* kSub = "camera";
  calib::CameraCalibrationConfig config;
  config.board.cols = 0;
  std::string out_path;
  bool json = false;
  std::vector<std::string> images;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    const char* v = (i + 1 < argc) ? argv[i + 1] : nullptr;
    auto need = [&](const char* what) -> bool {
      if (v == nullptr) return false;
      ++i;
      (void)what;
      return true;
    };
    if (arg == "--json") {
      json = true;
    } else if (arg == "--zero-tangent") {
      config.zero_tangent = true;
    } else if (arg == "--fix-principal-point") {
      config.fix_principal_point = true;
    } else if (arg == "--board-size") {
      if (!need("CxR")) return usage_error(kSub, "--board-size needs a value: CxR inner corners, e.g. 9x6");
      int used = 0;
      if (std::sscanf(v, "%dx%d%n", &config.board.cols, &config.board.rows, &used) != 2 || v[used] != '\0' ||
          config.board.cols < 2 ||
          config.board.rows < 2 || config.board.cols > 100 || config.board.rows > 100) {
        return usage_error(kSub, std::string("--board-size '") + v + "' is not CxR inner corners (2..100 each), e.g. 9x6");
      }
    } else if (arg == "--square-mm") {
      if (!need("S") || !parse_double(v, config.board.square_mm) || !(config.board.square_mm > 0.0)) {
        return usage_error(kSub, "--square-mm needs a square size > 0 (mm)");
      }
    } else if (arg == "--min-views") {
      double n = 0;
      if (!need("N") || !parse_double(v, n) || n < 3 || n > 10000 || n != static_cast<int>(n)) {
        return usage_error(kSub, "--min-views needs a whole number >= 3");
      }
      config.min_views = static_cast<int>(n);
    } else if (arg == "--fix-aspect-ratio") {
      if (!need("R") || !parse_double(v, config.aspect_ratio) || !(config.aspect_ratio > 0.0)) {
        return usage_error(kSub, "--fix-aspect-ratio needs fx/fy > 0 (1 for square pixels)");
      }
      config.fix_aspect_ratio = true;
    } else if (arg == "--out") {
      if (!need("K.yaml")) return usage_error(kSub, "--out needs a file name");
      out_path = v;
    } else if (arg.size() > 1 && arg[0] == '-') {
      return usage_error(kSub, "unknown option '" + arg + "'");
    } else {
      images.push_back(arg);
    }
  }
  if (config.board.cols == 0) return usage_error(kSub, "--board-size CxR is required (inner corners, e.g. 9x6)");
  if (!(config.board.square_mm > 0.0)) return usage_error(kSub, "--square-mm S is required");
  if (out_path.empty()) return usage_error(kSub, "--out K.yaml is required");
  if (images.empty()) return usage_error(kSub, "expected chessboard IMAGEs");

  std::vector<calib::ChessboardView> views;
  cv::Size size;
  std::string no_board;
  for (const std::string& path : images) {
    cv::Mat grey;
    try {
      grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception& e) {
      return usage_error(kSub, path + ": " + e.msg);
    }
    if (grey.empty()) return usage_error(kSub, path + ": cannot read as an image (missing, truncated, or not PNG/JPEG/...)");
    if (size.area() == 0) size = grey.size();
    if (grey.size() != size) {
      return usage_error(kSub, path + ": image is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                                   ", the first was " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                   " (one camera, one resolution)");
    }
    calib::ChessboardView view;
    view.name = path;
    view.found = calib::find_chessboard(grey, config.board, view.corners);
    if (!view.found) no_board += (no_board.empty() ? "" : ", ") + path;
    if (!json) std::printf("%s: %s\n", path.c_str(), view.found ? "board found" : "no board");
    views.push_back(std::move(view));
  }
  auto result = calib::calibrate_camera(views, size, config);
  if (!result) {
    if (!no_board.empty()) std::fprintf(stderr, "edgepose calibrate camera: no %dx%d board in: %s\n", config.board.cols, config.board.rows, no_board.c_str());
    return usage_error(kSub, std::string(result.error().message()));
  }
  if (auto s = calib::write_camera_calibration(out_path.c_str(), *result); !s) {
    return usage_error(kSub, std::string(s.error().message()));
  }
  const Eigen::Matrix3d& K = result->camera.K;
  if (json) {
    std::string per_view = "[";
    for (std::size_t i = 0; i < result->views.size(); ++i) {
      JsonLine j;
      j.add("image", result->views[i].name).add("rms_px", result->views[i].rms_px);
      per_view += (i ? ", " : "") + j.str();
    }
    std::string missing = "[";
    for (const auto& v : views) {
      if (!v.found) missing += (missing.size() > 1 ? ", " : "") + JsonLine::quote(v.name);
    }
    JsonLine j;
    j.add("out", out_path)
        .add("views_used", static_cast<std::uint64_t>(result->views.size()))
        .add("images", static_cast<std::uint64_t>(views.size()))
        .add_raw("no_board", missing + "]")
        .add("image_width", static_cast<std::uint64_t>(size.width))
        .add("image_height", static_cast<std::uint64_t>(size.height))
        .add("fx", K(0, 0)).add("fy", K(1, 1)).add("cx", K(0, 2)).add("cy", K(1, 2))
        .add_raw("std_dev_fx_fy_cx_cy", number_list(result->std_dev_fx_fy_cx_cy.data(), 4))
        .add_raw("distortion", number_list(result->camera.distortion.data(), result->camera.distortion.size()))
        .add("rms_px", result->rms_px)
        .add_raw("per_view", per_view + "]");
    std::puts(j.str().c_str());
  } else {
    const auto& sd = result->std_dev_fx_fy_cx_cy;
    std::printf("calibrated from %zu of %zu images (%dx%d): fx %.2f +- %.2f, fy %.2f +- %.2f, cx %.2f +- %.2f, "
                "cy %.2f +- %.2f px\n",
                result->views.size(), views.size(), size.width, size.height, K(0, 0), sd(0), K(1, 1), sd(1), K(0, 2),
                sd(2), K(1, 2), sd(3));
    const auto& d = result->camera.distortion;
    std::printf("distortion k1 %.5f k2 %.5f p1 %.5f p2 %.5f k3 %.5f; rms %.3f px; wrote %s\n", d[0], d[1], d[2], d[3], d[4],
                result->rms_px, out_path.c_str());
  }
  return kExitOk;
}

// ---- hand-eye -----------------------------------------------------------------------------------

int hand_eye(int argc, char** argv) {
  constexpr const char* kSub = "hand-eye";
  calib::HandEyeConfig config;
  std::string mode, method, robot_path, target_path, out_path;
  bool json = false, robot_world = false;
  calib::PoseCsvFormat robot_fmt, target_fmt;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--json") {
      json = true;
      continue;
    }
    if (arg == "--robot-world") {
      robot_world = true;
      continue;
    }
    if (arg.size() > 1 && arg[0] != '-') return usage_error(kSub, "unexpected argument '" + arg + "'");
    if (i + 1 >= argc) return usage_error(kSub, arg.rfind("--", 0) == 0 ? arg + " needs a value" : "unknown option '" + arg + "'");
    const char* v = argv[++i];
    double d = 0;
    if (arg == "--mode") {
      mode = v;
    } else if (arg == "--method") {
      method = v;
    } else if (arg == "--robot") {
      robot_path = v;
    } else if (arg == "--target") {
      target_path = v;
    } else if (arg == "--out") {
      out_path = v;
    } else if (arg == "--rotation" || arg == "--robot-rotation" || arg == "--target-rotation") {
      const auto c = core::parse_rotation_convention(v);
      if (!c) {
        return usage_error(kSub, arg + " '" + v + "': use intrinsic_zyx, fixed_xyz, intrinsic_zyz, rotation_vector or quaternion_wxyz");
      }
      if (arg != "--target-rotation") robot_fmt.rotation = *c;
      if (arg != "--robot-rotation") target_fmt.rotation = *c;
    } else if (arg == "--angles") {
      if (std::strcmp(v, "deg") != 0 && std::strcmp(v, "rad") != 0) return usage_error(kSub, "--angles must be deg or rad");
      robot_fmt.degrees = target_fmt.degrees = std::strcmp(v, "deg") == 0;
    } else if (arg == "--min-rotation-deg") {
      if (!parse_double(v, d) || d < 0.0 || d > 90.0) return usage_error(kSub, "--min-rotation-deg needs 0..90");
      config.min_rotation_deg = d;
    } else if (arg == "--min-axis-angle-deg") {
      if (!parse_double(v, d) || d < 0.0 || d > 90.0) return usage_error(kSub, "--min-axis-angle-deg needs 0..90");
      config.min_axis_angle_deg = d;
    } else {
      return usage_error(kSub, "unknown option '" + arg + "'");
    }
  }
  const auto m = calib::parse_hand_eye_mode(mode);
  if (mode.empty()) return usage_error(kSub, "--mode eye-in-hand|eye-to-hand is required");
  if (!m) return usage_error(kSub, "--mode must be eye-in-hand or eye-to-hand, not '" + mode + "'");
  config.mode = *m;
  if (method.empty()) method = robot_world ? "shah" : "tsai";
  const auto me = calib::parse_hand_eye_method(method);
  if (!me) return usage_error(kSub, "--method '" + method + "': use tsai, park, horaud, andreff, daniilidis (or shah, li with --robot-world)");
  if (calib::is_robot_world(*me) != robot_world) {
    return usage_error(kSub, robot_world ? "--robot-world takes --method shah or li" : "--method " + method + " needs --robot-world");
  }
  config.method = *me;
  if (robot_path.empty()) return usage_error(kSub, "--robot R.csv is required (T_base_gripper per row)");
  if (target_path.empty()) return usage_error(kSub, "--target T.csv is required (T_cam_target per row)");
  if (out_path.empty()) return usage_error(kSub, "--out HE.yaml is required");

  auto robot = calib::read_pose_csv(robot_path.c_str(), robot_fmt);
  if (!robot) return usage_error(kSub, std::string(robot.error().message()));
  auto target = calib::read_pose_csv(target_path.c_str(), target_fmt);
  if (!target) return usage_error(kSub, std::string(target.error().message()));
  auto r = calib::calibrate_hand_eye(*robot, *target, config);
  if (!r) return usage_error(kSub, std::string(r.error().message()));
  if (auto s = calib::write_hand_eye(out_path.c_str(), *r, config, static_cast<int>(robot->size()), robot_fmt); !s) {
    return usage_error(kSub, std::string(s.error().message()));
  }
  const bool in_hand = config.mode == calib::HandEyeMode::eye_in_hand;
  const char* t_name = in_hand ? "T_gripper_cam" : "T_base_cam";
  const auto& res = r->residuals;
  Eigen::Matrix4d T_m = r->X.matrix();
  T_m.topRightCorner<3, 1>() /= 1000.0;
  if (json) {
    JsonLine j;
    j.add("out", out_path).add("mode", calib::to_string(config.mode)).add("method", calib::to_string(config.method))
        .add("poses", static_cast<std::uint64_t>(robot->size())).add("T_name", t_name).add_raw("T", matrix_json(T_m));
    if (robot_world) {
      Eigen::Matrix4d Z_m = r->Z.matrix();
      Z_m.topRightCorner<3, 1>() /= 1000.0;
      j.add("Z_name", in_hand ? "T_base_target" : "T_gripper_target").add_raw("Z", matrix_json(Z_m));
    }
    j.add("pairs", static_cast<std::uint64_t>(res.pairs))
        .add("rms_translation_mm", res.rms_translation_mm).add("max_translation_mm", res.max_translation_mm)
        .add("rms_rotation_deg", res.rms_rotation_deg).add("max_rotation_deg", res.max_rotation_deg)
        .add("median_angle_mismatch_deg", res.median_angle_mismatch_deg)
        .add("max_motion_rotation_deg", r->max_motion_rotation_deg).add("max_axis_spread_deg", r->max_axis_spread_deg);
    std::puts(j.str().c_str());
  } else {
    const auto uvw = core::to_convention(r->X.linear(), core::RotationConvention::intrinsic_zyx);
    constexpr double kDeg = 180.0 / std::numbers::pi;
    std::printf("%s (%s, %s, %zu poses): t = [%.3f, %.3f, %.3f] mm, u,v,w = [%.3f, %.3f, %.3f] deg\n", t_name,
                std::string(calib::to_string(config.mode)).c_str(), std::string(calib::to_string(config.method)).c_str(),
                robot->size(), r->X.translation()(0), r->X.translation()(1), r->X.translation()(2), uvw[0] * kDeg,
                uvw[1] * kDeg, uvw[2] * kDeg);
    std::printf("AX = XB residuals over %d pairs: translation rms %.3f mm (max %.3f), rotation rms %.4f deg (max %.4f, "
                "rows %d and %d); wrote %s\n",
                res.pairs, res.rms_translation_mm, res.max_translation_mm, res.rms_rotation_deg, res.max_rotation_deg,
                res.worst_i + 1, res.worst_j + 1, out_path.c_str());
  }
  if (res.median_angle_mismatch_deg > 1.0) {
    std::fprintf(stderr,
                 "edgepose calibrate hand-eye: warning: robot and target motions rotate by different angles (median "
                 "%.2f deg): check the row order, --robot-rotation/--target-rotation and --angles\n",
                 res.median_angle_mismatch_deg);
  } else if (res.rms_rotation_deg > 1.0) {
    std::fprintf(stderr, "edgepose calibrate hand-eye: warning: rotation residual %.2f deg is large: check --mode\n",
                 res.rms_rotation_deg);
  }
  return kExitOk;
}

#endif

}  // namespace

int cmd_calibrate(int argc, char** argv) {
  if (argc < 3 || std::strcmp(argv[2], "--help") == 0 || std::strcmp(argv[2], "-h") == 0) {
    std::puts(kUsage);
    return argc < 3 ? kExitUsage : kExitOk;
  }
  const bool is_camera = std::strcmp(argv[2], "camera") == 0;
  if (!is_camera && std::strcmp(argv[2], "hand-eye") != 0) {
    return usage_error(argv[2], "unknown subcommand (camera, hand-eye)");
  }
  for (int i = 3; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::puts(kUsage);
      return kExitOk;
    }
  }
#if defined(EDGEPOSE_HAVE_CALIBRATE)
  return is_camera ? camera(argc, argv) : hand_eye(argc, argv);
#else
  return usage_error(argv[2], "not built: this edgepose has no OpenCV calib3d/imgcodecs");
#endif
}

}  // namespace edgepose::tools
