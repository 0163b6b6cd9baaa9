# SPDX-License-Identifier: Apache-2.0
# Planar target (charging-station marker) locator: needs OpenCV's features2d and calib3d.
if(NOT EDGEPOSE_HAVE_OPENCV)
  return()
endif()
if(COMMAND edgepose_find_opencv)
  edgepose_find_opencv(core imgproc features2d calib3d)
else()
  find_package(OpenCV QUIET COMPONENTS core imgproc features2d calib3d)
endif()
if(NOT OpenCV_FOUND)
  message(STATUS "planar_target: OpenCV features2d/calib3d not found, not built")
  return()
endif()
edgepose_estimator(planar_target .
  SOURCES fast_hessian.cpp binary_matcher.cpp deblur.cpp wiener_deblur.cpp camera_intrinsics.cpp lens_distortion.cpp dense_homography.cpp planar_pose.cpp planar_target.cpp
  DEPS ${OpenCV_LIBS})
if(OpenCV_INCLUDE_DIRS)
  target_include_directories(edgepose_est_planar_target SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
endif()
edgepose_backend_note(OPENCV "planar target locator (est_planar_target)")
