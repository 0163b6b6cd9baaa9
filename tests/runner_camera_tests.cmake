# SPDX-License-Identifier: Apache-2.0
# The runner's camera pipelines end to end (issues 5/6), included from tests/CMakeLists.txt:
#   integration_runner_camera         replay-images -> planar-target -> pose file and Modbus (mbpoll)
#   integration_runner_camera_aravis  arv-fake-gv-camera-0.8 in a network namespace -> aravis -> sink;
#                                     kill and restart the simulator (RUN_SERIAL, see aravis_tests.cmake)
#   integration_runner_binpick        binpick render -> replay-images -> binpick-pnp -> pose file
#   unit_board_camera                 the camera: / planar_target: board schema (needs no OpenCV)
edgepose_test(unit_board_camera LABEL unit SOURCES unit/board_camera_test.cpp DEPS edgepose::runtime edgepose_test_support)
#   alloc_runner_frames               the runner's loop: no allocation per frame (an in-memory camera)
if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_runner_frames LABEL alloc SOURCES alloc/runner_frames_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::runtime edgepose_test_support Eigen3::Eigen)
  target_compile_definitions(alloc_runner_frames PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_runner_frames PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_runner_frames PRIVATE -UNDEBUG)
endif()

if(NOT TARGET edgepose_est_planar_target OR NOT EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
set(runner_camera_emulator "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 runner_camera_emulator)
endif()
set(runner_camera_samples ${CMAKE_CURRENT_BINARY_DIR}/opencv_samples)  # shared with planar_target_tests.cmake

edgepose_test(integration_runner_camera LABEL integration
              SOURCES integration/runner_camera_test.cpp integration/cli_process.cpp
              DEPS edgepose_test_support edgepose_modbus_test_peer edgepose_dep::opencv nlohmann_json::nlohmann_json Eigen3::Eigen)
target_include_directories(integration_runner_camera PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_compile_definitions(integration_runner_camera PRIVATE EDGEPOSE_CLI_EMULATOR="${runner_camera_emulator}"
                           EDGEPOSE_OPENCV_SAMPLES_DIR="${runner_camera_samples}")
add_dependencies(integration_runner_camera edgepose)

if(TARGET edgepose_aravis_sim)
  edgepose_aravis_sim_test(integration_runner_camera_aravis LABEL integration
                           SOURCES integration/runner_camera_aravis_test.cpp integration/cli_process.cpp
                           DEPS edgepose_dep::opencv nlohmann_json::nlohmann_json Eigen3::Eigen)
  target_include_directories(integration_runner_camera_aravis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(integration_runner_camera_aravis PRIVATE EDGEPOSE_CLI_EMULATOR="${runner_camera_emulator}"
                             EDGEPOSE_OPENCV_SAMPLES_DIR="${runner_camera_samples}" EDGEPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EDGEPOSE_CLI="$<TARGET_FILE:edgepose>")
  add_dependencies(integration_runner_camera_aravis edgepose)
endif()

# binpick-pnp through the runner: needs the estimator and the renderer (`edgepose binpick render`).
if(TARGET edgepose_est_bin_picking_pnp AND TARGET edgepose_binpick_sim)
  edgepose_test(integration_runner_binpick LABEL integration
                SOURCES integration/runner_binpick_test.cpp integration/cli_process.cpp
                DEPS edgepose_test_support edgepose_dep::opencv nlohmann_json::nlohmann_json Eigen3::Eigen)
  target_include_directories(integration_runner_binpick PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
  target_compile_definitions(integration_runner_binpick PRIVATE EDGEPOSE_CLI_EMULATOR="${runner_camera_emulator}")
  add_dependencies(integration_runner_binpick edgepose)
endif()
