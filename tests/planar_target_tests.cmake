# SPDX-License-Identifier: Apache-2.0
# Planar target tests, included from tests/CMakeLists.txt when the estimator is built: graf1 ->
# graf3 against OpenCV's ground truth, synthetic poses, no-target images, the CLI.
if(NOT TARGET edgepose_est_planar_target OR NOT EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  return()
endif()
set(planar_samples_dir ${CMAKE_CURRENT_BINARY_DIR}/opencv_samples)
edgepose_test(unit_planar_target LABEL unit
              SOURCES unit/planar_target_graf_test.cpp unit/planar_target_pose_test.cpp
              DEPS edgepose::est_planar_target edgepose_dep::opencv)
target_compile_definitions(unit_planar_target PRIVATE EDGEPOSE_OPENCV_SAMPLES_DIR="${planar_samples_dir}")
