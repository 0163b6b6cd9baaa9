# SPDX-License-Identifier: Apache-2.0
# Calibration tools (issue 5): chessboard intrinsics (synthetic views and OpenCV's left01..14.jpg
# with its shipped intrinsics), K.yaml and HE.yaml files, the pose CSV, hand-eye solvers, the CLI.
if(NOT TARGET edgepose_calibrate OR NOT EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  return()
endif()
set(calib_samples_dir ${CMAKE_CURRENT_BINARY_DIR}/opencv_calib_samples)
edgepose_test(unit_calibrate LABEL unit
              SOURCES unit/calibrate_camera_test.cpp unit/calibrate_intrinsics_file_test.cpp
                      unit/calibrate_hand_eye_test.cpp unit/calibrate_pose_csv_test.cpp
              DEPS edgepose::calibrate edgepose_dep::opencv)
target_compile_definitions(unit_calibrate PRIVATE EDGEPOSE_OPENCV_SAMPLES_DIR="${calib_samples_dir}")

set(calib_cli_emulator "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 calib_cli_emulator)
endif()
find_package(nlohmann_json 3 REQUIRED)
edgepose_test(integration_calibrate_cli LABEL integration
              SOURCES integration/calibrate_cli_test.cpp integration/cli_process.cpp
              DEPS edgepose::calibrate edgepose_test_support edgepose_dep::opencv nlohmann_json::nlohmann_json)
target_include_directories(integration_calibrate_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_compile_definitions(integration_calibrate_cli PRIVATE EDGEPOSE_CLI_EMULATOR="${calib_cli_emulator}"
                           EDGEPOSE_OPENCV_SAMPLES_DIR="${calib_samples_dir}")
add_dependencies(integration_calibrate_cli edgepose)
