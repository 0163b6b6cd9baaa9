# SPDX-License-Identifier: Apache-2.0
# edgepose_calibrate: chessboard camera calibration, K.yaml read/write, hand-eye calibration and
# its pose CSV (used by `edgepose calibrate`). Needs OpenCV core, imgproc and calib3d.
if(NOT EDGEPOSE_HAVE_OPENCV)
  return()
endif()
if(COMMAND edgepose_find_opencv)
  edgepose_find_opencv(core imgproc calib3d)
else()
  find_package(OpenCV QUIET COMPONENTS core imgproc calib3d)
endif()
if(NOT OpenCV_FOUND)
  message(STATUS "calibrate: OpenCV calib3d not found, edgepose calibrate not built")
  return()
endif()
edgepose_library(calibrate
  SOURCES src/camera_intrinsics.cpp src/chessboard_calibration.cpp src/pose_csv.cpp src/hand_eye.cpp
          src/hand_eye_file.cpp
  PUBLIC_DEPS edgepose::core ${OpenCV_LIBS})
if(OpenCV_INCLUDE_DIRS)
  target_include_directories(edgepose_calibrate SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
endif()
