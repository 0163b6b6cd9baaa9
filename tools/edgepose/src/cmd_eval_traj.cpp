// SPDX-License-Identifier: Apache-2.0
// edgepose eval-traj: accuracy of an estimated trajectory against ground truth.
#include <cstdio>
#include <string>

#include "cli_args.hpp"
#include "commands.hpp"
#include "json_line.hpp"
#include "trajectory_metrics.hpp"

namespace edgepose::tools {

int cmd_eval_traj(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--json", "--help"}, {"--estimate", "--ground-truth"});
  if (args.flag("--help")) {
    std::puts("usage: edgepose eval-traj --estimate E.txt --ground-truth G.txt [--json]\n\n"
              "Compares two KITTI pose files pose by pose: ATE RMSE as is and after SE(3) alignment,\n"
              "KITTI-style relative translation (%) and rotation (deg/m), and the final drift.");
    return kExitOk;
  }
  if (!args.error().empty() || !args.option("--estimate") || !args.option("--ground-truth")) {
    std::fprintf(stderr, "edgepose eval-traj: %s\n",
                 args.error().empty() ? "--estimate and --ground-truth are required" : args.error().c_str());
    return kExitUsage;
  }
  auto est = read_kitti_poses(*args.option("--estimate"));
  auto gt = est ? read_kitti_poses(*args.option("--ground-truth")) : core::Result<Trajectory>(core::fail(est.error()));
  core::Result<TrajectoryErrors> e = gt ? evaluate_trajectory(*est, *gt) : core::Result<TrajectoryErrors>(core::fail(gt.error()));
  if (!e) {
    std::fprintf(stderr, "edgepose eval-traj: %s\n", e.error().message().data());
    return kExitUsage;
  }
  const double pct = e->path_length_m > 0 ? 100.0 * e->ate_rmse_aligned_m / e->path_length_m : 0.0;
  if (args.flag("--json")) {
    JsonLine j;
    j.add("poses", static_cast<std::uint64_t>(e->poses)).add("path_length_m", e->path_length_m)
        .add("ate_rmse_m", e->ate_rmse_m).add("ate_rmse_aligned_m", e->ate_rmse_aligned_m).add("ate_aligned_pct", pct)
        .add("rpe_translation_pct", e->rpe_translation_pct).add("rpe_rotation_deg_per_m", e->rpe_rotation_deg_per_m)
        .add("final_drift_m", e->final_drift_m).add("backward_steps", static_cast<std::uint64_t>(e->backward_steps))
        .add("stalled_steps", static_cast<std::uint64_t>(e->stalled_steps));
    std::puts(j.str().c_str());
  } else {
    std::printf("poses %zu, path %.2f m\nATE RMSE %.4f m (aligned %.4f m = %.3f %% of path)\n"
                "relative: %.3f %% translation, %.5f deg/m rotation\nfinal drift %.4f m, %zu steps backwards, %zu stalled (under half the true step)\n",
                e->poses, e->path_length_m, e->ate_rmse_m, e->ate_rmse_aligned_m, pct, e->rpe_translation_pct,
                e->rpe_rotation_deg_per_m, e->final_drift_m, e->backward_steps, e->stalled_steps);
  }
  return kExitOk;
}

}  // namespace edgepose::tools
