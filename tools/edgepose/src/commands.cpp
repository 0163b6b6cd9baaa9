// SPDX-License-Identifier: Apache-2.0
#include "commands.hpp"

#include <array>

namespace edgepose::tools {

int cmd_run(int argc, char** argv);
int cmd_version(int argc, char** argv);
int cmd_board(int argc, char** argv);
int cmd_cloud_info(int argc, char** argv);
int cmd_odometry(int argc, char** argv);
int cmd_eval_traj(int argc, char** argv);
int cmd_tunnel_sim(int argc, char** argv);
int cmd_bus_monitor(int argc, char** argv);
int cmd_binpick(int argc, char** argv);
int cmd_target(int argc, char** argv);
int cmd_calibrate(int argc, char** argv);

std::span<const Command> commands() {
  static constexpr std::array<Command, 11> kCommands = {{
      {"run", "run a board's pipeline: source -> estimator -> outputs", cmd_run},
      {"board", "validate a board file and list what it declares", cmd_board},
      {"odometry", "lidar odometry over a recorded sequence -> KITTI poses", cmd_odometry},
      {"eval-traj", "trajectory accuracy against ground truth (ATE, relative errors)", cmd_eval_traj},
      {"tunnel-sim", "write a simulated mine-tunnel lidar sequence (KITTI layout, exact poses)", cmd_tunnel_sim},
      {"bus-monitor", "decode a cell's buses: Modbus register map, CAN pose frames, MAVLink", cmd_bus_monitor},
      {"binpick", "bin picking: fit per-axis OLS pose models with stepwise AIC selection", cmd_binpick},
      {"target", "locate a known planar target (template + size) in images -> camera-from-target pose", cmd_target},
      {"calibrate", "camera intrinsics from chessboard views (K.yaml); hand-eye from robot/target poses (HE.yaml)", cmd_calibrate},
      {"cloud-info", "read a KITTI/PCD/PLY file and summarise it", cmd_cloud_info},
      {"version", "print version, architecture and built-in backends", cmd_version},
  }};
  return kCommands;
}

}  // namespace edgepose::tools
