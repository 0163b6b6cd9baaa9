# SPDX-License-Identifier: Apache-2.0
# Mine-roadway lidar simulator for tests, benchmarks and the host-sim demo.
edgepose_library(tunnel_sim
  SOURCES src/section.cpp src/centreline.cpp src/value_noise.cpp src/tunnel_geometry.cpp
          src/lidar_model.cpp src/trajectory.cpp src/tunnel_simulator.cpp src/presets.cpp
          src/kitti_sequence.cpp src/motion_prior.cpp
  PUBLIC_DEPS edgepose::core Eigen3::Eigen)
