# SPDX-License-Identifier: Apache-2.0
edgepose_library(core
  SOURCES src/error.cpp src/time.cpp src/buffer_pool.cpp src/pose.cpp src/rotation.cpp
  PUBLIC_DEPS Eigen3::Eigen tl::expected)
