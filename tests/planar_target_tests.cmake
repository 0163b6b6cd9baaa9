# SPDX-License-Identifier: Apache-2.0
# Planar target tests, included from tests/CMakeLists.txt when the estimator is built: graf1 ->
# graf3 against OpenCV's ground truth, synthetic poses, no-target images, the CLI.
if(NOT TARGET edgepose_est_planar_target OR NOT EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  return()
endif()
set(planar_samples_dir ${CMAKE_CURRENT_BINARY_DIR}/opencv_samples)
edgepose_test(unit_planar_target LABEL unit
              SOURCES unit/planar_target_graf_test.cpp unit/planar_target_pose_test.cpp unit/planar_target_features_test.cpp unit/planar_target_colour_test.cpp unit/planar_target_deblur_test.cpp unit/planar_target_dense_test.cpp
              DEPS edgepose::est_planar_target edgepose_dep::opencv)
target_compile_definitions(unit_planar_target PRIVATE EDGEPOSE_OPENCV_SAMPLES_DIR="${planar_samples_dir}")

# The CLI end to end (started through the cross emulator when there is one, as integration/ does).
find_package(nlohmann_json 3 REQUIRED)
set(planar_cli_emulator "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 planar_cli_emulator)
endif()
edgepose_test(integration_planar_target_cli LABEL integration
              SOURCES integration/planar_target_cli_test.cpp integration/cli_process.cpp
              DEPS edgepose_test_support edgepose_dep::opencv nlohmann_json::nlohmann_json)
target_include_directories(integration_planar_target_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_compile_definitions(integration_planar_target_cli PRIVATE EDGEPOSE_CLI_EMULATOR="${planar_cli_emulator}"
                           EDGEPOSE_OPENCV_SAMPLES_DIR="${planar_samples_dir}")
add_dependencies(integration_planar_target_cli edgepose)

# Fixed memory in our own code (OpenCV's internal allocations are marked at each call).
if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_planar_target LABEL alloc SOURCES alloc/planar_target_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::est_planar_target Eigen3::Eigen)
  target_compile_definitions(alloc_planar_target PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_planar_target PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_planar_target PRIVATE -UNDEBUG)
endif()

# Frame times (label bench, off by default like the peer benchmarks):
#   cmake --preset host-sim -DEDGEPOSE_BUILD_BENCHMARKS=ON && ctest --test-dir build/host-sim -L bench -R PlanarTarget -V
if(EDGEPOSE_BUILD_BENCHMARKS)
  edgepose_test(bench_planar_target LABEL bench SOURCES bench/planar_target_bench.cpp
                DEPS edgepose::est_planar_target edgepose_dep::opencv)
  target_include_directories(bench_planar_target PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(bench_planar_target PRIVATE EDGEPOSE_OPENCV_SAMPLES_DIR="${planar_samples_dir}")
endif()
if(EDGEPOSE_BUILD_BENCHMARKS)
  edgepose_test(bench_planar_target_rendered LABEL bench SOURCES bench/planar_target_rendered_bench.cpp
                DEPS edgepose::est_planar_target edgepose_dep::opencv)
  target_include_directories(bench_planar_target_rendered PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(bench_planar_target_rendered PRIVATE EDGEPOSE_OPENCV_SAMPLES_DIR="${planar_samples_dir}")
endif()
