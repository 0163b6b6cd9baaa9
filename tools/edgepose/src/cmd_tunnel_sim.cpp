// SPDX-License-Identifier: Apache-2.0
// edgepose tunnel-sim: writes a simulated mine-tunnel lidar sequence in KITTI layout.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli_args.hpp"
#include "commands.hpp"
#include "edgepose/tunnel_sim/kitti_sequence.hpp"
#include "edgepose/tunnel_sim/presets.hpp"

namespace edgepose::tools {

int cmd_tunnel_sim(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--help", "--no-distortion"}, {"--preset", "--sweeps", "--out", "--lidar", "--seed"});
  if (args.flag("--help")) {
    std::puts("usage: edgepose tunnel-sim --preset features|featureless|mixed --out DIR [--sweeps N]\n"
              "                           [--lidar vlp16|hdl32] [--seed S] [--no-distortion]\n\n"
              "Ray-casts a spinning lidar through a parametric mine roadway along a quadrotor flight and\n"
              "writes DIR/velodyne/NNNNNN.bin, DIR/poses.txt (exact, first sweep = identity), DIR/times.txt\n"
              "and DIR/prior.txt (a flight controller's motion estimate: 5 % long, noisy; for odometry --prior).\n"
              "Without --sweeps the whole flight is written. See tools/tunnel_sim/README.md for the presets.");
    return kExitOk;
  }
  auto fail_usage = [](const std::string& what) {
    std::fprintf(stderr, "edgepose tunnel-sim: %s\n", what.c_str());
    return kExitUsage;
  };
  if (!args.error().empty()) return fail_usage(args.error());
  if (!args.option("--preset") || !args.option("--out")) return fail_usage("--preset and --out are required");
  auto config = tunnel_sim::preset(*args.option("--preset"));
  if (!config) return fail_usage("--preset: expected features, featureless or mixed, got '" + *args.option("--preset") + "'");
  if (auto lidar = args.option("--lidar")) {
    if (*lidar != "vlp16" && *lidar != "hdl32") return fail_usage("--lidar: expected vlp16 or hdl32, got '" + *lidar + "'");
    config->lidar = *lidar == "vlp16" ? tunnel_sim::vlp16() : tunnel_sim::hdl32();
  }
  if (args.flag("--no-distortion")) config->lidar.motion_distortion = false;
  auto whole = [](const std::string& v, long& out) {
    char* end = nullptr;
    out = std::strtol(v.c_str(), &end, 10);
    return end != v.c_str() && *end == '\0';
  };
  long sweeps = tunnel_sim::kWholeFlight;
  if (auto v = args.option("--sweeps"); v && (!whole(*v, sweeps) || sweeps <= 0)) return fail_usage("--sweeps: expected a positive whole number");
  if (auto v = args.option("--seed")) {
    long seed = 0;
    if (!whole(*v, seed) || seed < 0) return fail_usage("--seed: expected a whole number >= 0");
    config->tunnel.seed = static_cast<std::uint64_t>(seed);
    config->lidar.seed = static_cast<std::uint64_t>(seed) + 1;
  }
  if (auto ok = tunnel_sim::write_kitti_sequence(*config, *args.option("--out"), static_cast<int>(sweeps)); !ok) {
    return fail_usage(std::string(ok.error().message()));
  }
  return kExitOk;
}

}  // namespace edgepose::tools
