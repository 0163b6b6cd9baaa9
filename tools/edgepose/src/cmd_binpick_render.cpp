// SPDX-License-Identifier: Apache-2.0
// edgepose binpick render: a simulated bin-picking data set (docs/binpick-sim.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "cli_args.hpp"
#include "commands.hpp"
#include "edgepose/binpick_sim/dataset.hpp"
#include "edgepose/binpick_sim/pose_sampler.hpp"

namespace edgepose::tools {

namespace {

namespace sim = binpick_sim;

constexpr const char* kUsage =
    "usage: edgepose binpick render --out DIR [--count N] [--seed S] [--jobs J]\n"
    "         [--camera-height-mm 500] [--k1 0] [--noise-dn 2] [--defocus-px 0.6]\n"
    "         [--motion-px 0] [--motion-angle-deg 0] [--supersample 4] [--x-half-mm 60] [--y-half-mm 40]\n"
    "         [--tilt-max-deg 4] [--max-stack 2] [--empty]\n\n"
    "Renders N (default 150) images of the 144 x 20 x 6.5 mm wooden block on the bin floor through the\n"
    "Basler acA3800-10gc + 12 mm lens at half resolution (1920 x 1374), at random poses drawn from the\n"
    "seed (default 1): DIR/img_NNNN.png, labels.csv (image,X,Y,Z,U,V,W: stage frame, mm and Epson\n"
    "U/V/W degrees, U in [-90, 90)), poses.csv (camera-from-block 4x4, m, row-major), K.yaml and\n"
    "cell.yaml. --empty adds empty.png, the bin without a block. The output depends only on the\n"
    "options, not on --jobs (default: all cores).";

int usage_error(const std::string& what) {
  std::fprintf(stderr, "edgepose binpick render: %s (edgepose binpick render --help)\n", what.c_str());
  return kExitUsage;
}

bool parse_number(const std::optional<std::string>& s, double& out, double lo, double hi) {
  if (!s) return true;
  char* end = nullptr;
  const double v = std::strtod(s->c_str(), &end);
  if (end == s->c_str() || *end != '\0' || !(v >= lo && v <= hi)) return false;
  out = v;
  return true;
}

}  // namespace

int cmd_binpick_render(int argc, char** argv) {
  const CliArgs args(argc, argv, 3, {"--help", "--empty"},
                     {"--out", "--count", "--seed", "--jobs", "--camera-height-mm", "--k1", "--noise-dn",
                      "--defocus-px", "--motion-px", "--motion-angle-deg", "--supersample", "--x-half-mm",
                      "--y-half-mm", "--tilt-max-deg", "--max-stack"});
  if (args.flag("--help")) {
    std::puts(kUsage);
    return kExitOk;
  }
  if (!args.error().empty()) return usage_error(args.error());
  if (!args.positionals().empty()) return usage_error("unexpected argument '" + args.positionals().front() + "'");
  if (!args.option("--out")) return usage_error("--out DIR is required");

  sim::SceneConfig scene;
  sim::PoseRanges ranges;
  double count = 150, seed = 1, jobs = std::max(1U, std::thread::hardware_concurrency()), k1 = 0, supersample = 4,
         max_stack = ranges.max_stack;
  struct Num {
    const char* name;
    double* out;
    double lo, hi;
  };
  const Num nums[] = {{"--count", &count, 0, 100000},
                      {"--seed", &seed, 0, 9007199254740992.0},
                      {"--jobs", &jobs, 1, 256},
                      {"--camera-height-mm", &scene.camera_height_mm, 200, 2000},
                      {"--k1", &k1, -0.5, 0.5},
                      {"--noise-dn", &scene.noise_sigma_dn, 0, 50},
                      {"--defocus-px", &scene.defocus_sigma_px, 0, 20},
                      {"--motion-px", &scene.motion_blur_px, 0, 100},
                      {"--motion-angle-deg", &scene.motion_angle_deg, -360, 360},
                      {"--supersample", &supersample, 1, 16},
                      {"--x-half-mm", &ranges.x_half_mm, 0, 1000},
                      {"--y-half-mm", &ranges.y_half_mm, 0, 1000},
                      {"--tilt-max-deg", &ranges.tilt_max_deg, 0, 30},
                      {"--max-stack", &max_stack, 0, 20}};
  for (const Num& n : nums) {
    if (!parse_number(args.option(n.name), *n.out, n.lo, n.hi)) {
      return usage_error(std::string(n.name) + " wants a number in [" + std::to_string(n.lo) + ", " + std::to_string(n.hi) + "]");
    }
  }
  scene.camera = sim::CameraModel::basler_aca3800_half(k1);
  scene.supersample = static_cast<int>(supersample);
  ranges.max_stack = static_cast<int>(max_stack);

  std::vector<sim::BlockPose> poses;
  try {
    poses = sim::sample_poses(scene, ranges, static_cast<std::size_t>(count), static_cast<std::uint64_t>(seed));
  } catch (const std::exception& e) {
    return usage_error(e.what());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string dir = *args.option("--out");
  if (auto ok = sim::write_dataset(dir, scene, poses, static_cast<std::uint64_t>(seed), static_cast<unsigned>(jobs),
                                   args.flag("--empty"));
      !ok) {
    std::fprintf(stderr, "edgepose binpick render: %s\n", std::string(ok.error().message()).c_str());
    return kExitFailure;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "edgepose binpick render: %zu images in %s (%.1f s)\n", poses.size(), dir.c_str(), s);
  return kExitOk;
}

}  // namespace edgepose::tools
