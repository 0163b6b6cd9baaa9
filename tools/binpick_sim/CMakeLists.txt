# SPDX-License-Identifier: Apache-2.0
# Simulated bin-picking cell (issue 5): renders the wooden block at known poses through a pinhole
# model of the Basler camera. Needs OpenCV's imgcodecs (PNG) and FileStorage (K.yaml).
if(NOT EDGEPOSE_HAVE_OPENCV_IMGCODECS OR NOT TARGET edgepose_dep::opencv)
  message(STATUS "binpick_sim: OpenCV imgcodecs not found, not built")
  return()
endif()
find_package(Threads REQUIRED)
edgepose_library(binpick_sim
  SOURCES src/cell_model.cpp src/block_renderer.cpp src/pose_sampler.cpp src/dataset.cpp
  PUBLIC_DEPS edgepose::core Eigen3::Eigen
  PRIVATE_DEPS edgepose::tunnel_sim edgepose_dep::opencv Threads::Threads)
