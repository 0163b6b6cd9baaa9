# SPDX-License-Identifier: Apache-2.0
# The runtime (board files, backend registry, runner) as a library the tests link, and the CLI.
add_library(edgepose_runtime src/board_file.cpp src/backend_registry.cpp src/runner.cpp src/cli_args.cpp
            src/odometry_config.cpp src/trajectory_metrics.cpp src/scan_estimator.cpp
            src/json_line.cpp src/modbus_cell_sink.cpp src/can_output.cpp src/pipeline_input.cpp src/frame_estimator.cpp)
add_library(edgepose::runtime ALIAS edgepose_runtime)
target_include_directories(edgepose_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(edgepose_runtime PUBLIC edgepose::hal_replay edgepose::hal_lidar edgepose::est_scan_centroid edgepose::est_lidar_odometry edgepose::hal_codec yaml-cpp)
target_compile_definitions(edgepose_runtime PRIVATE EDGEPOSE_FIRMWARE_VERSION=${PROJECT_VERSION_MAJOR}*256+${PROJECT_VERSION_MINOR})
target_link_libraries(edgepose_runtime PUBLIC edgepose::hal_modbus edgepose::hal_socketcan edgepose::hal_mavlink)
if(EDGEPOSE_HAVE_LIBMODBUS)
  target_link_libraries(edgepose_runtime PUBLIC edgepose::hal_libmodbus)
  target_compile_definitions(edgepose_runtime PUBLIC EDGEPOSE_HAVE_LIBMODBUS=1)
endif()
# Camera pipelines: the Aravis source and the planar-target image estimator when built.
if(TARGET edgepose_hal_aravis)
  target_link_libraries(edgepose_runtime PUBLIC edgepose::hal_aravis)  # defines EDGEPOSE_HAVE_ARAVIS
endif()
if(TARGET edgepose_est_planar_target AND EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  target_link_libraries(edgepose_runtime PUBLIC edgepose::est_planar_target edgepose_dep::opencv)
  target_compile_definitions(edgepose_runtime PUBLIC EDGEPOSE_HAVE_PLANAR_TARGET=1)
endif()
if(TARGET edgepose_est_bin_picking_pnp)  # the binpick-pnp image estimator (docs/bin-picking-pnp.md)
  target_link_libraries(edgepose_runtime PUBLIC edgepose::est_bin_picking_pnp)
  target_compile_definitions(edgepose_runtime PUBLIC EDGEPOSE_RUNNER_BINPICK_PNP=1)
endif()
edgepose_target_defaults(edgepose_runtime)

# Which backends this binary has, for `edgepose version`.
get_property(summary GLOBAL PROPERTY EDGEPOSE_BACKEND_SUMMARY)
set(built_backends "mock replay")
foreach(row IN LISTS summary)
  string(REPLACE "|" ";" f "${row}")
  list(GET f 0 lib)
  if(EDGEPOSE_HAVE_${lib})
    string(TOLOWER "${lib}" lib)
    string(APPEND built_backends " ${lib}-found")
  endif()
endforeach()

add_executable(edgepose src/main.cpp src/commands.cpp src/cmd_run.cpp src/cmd_version.cpp src/cmd_board.cpp
               src/cmd_cloud_info.cpp src/cmd_odometry.cpp src/cmd_eval_traj.cpp
               src/cmd_tunnel_sim.cpp src/cmd_bus_monitor.cpp src/bus_monitor_print.cpp src/cmd_target.cpp)
target_link_libraries(edgepose PRIVATE edgepose::runtime edgepose::tunnel_sim)
# edgepose binpick (issue 5): the regression fit and its model file.
find_package(nlohmann_json 3 REQUIRED)  # --json lines at full precision
target_sources(edgepose PRIVATE src/cmd_binpick.cpp)
target_link_libraries(edgepose PRIVATE edgepose::est_bin_picking nlohmann_json::nlohmann_json)
if(TARGET edgepose_binpick_sim)  # binpick render / train / locate: need OpenCV with imgcodecs
  target_sources(edgepose PRIVATE src/cmd_binpick_render.cpp)
  target_link_libraries(edgepose PRIVATE edgepose::binpick_sim)
  target_compile_definitions(edgepose PRIVATE EDGEPOSE_HAVE_BINPICK_SIM=1)
  if(TARGET edgepose_est_bin_picking_vision)
    target_sources(edgepose PRIVATE src/cmd_binpick_locate.cpp)
    target_link_libraries(edgepose PRIVATE edgepose::est_bin_picking_vision)
    target_compile_definitions(edgepose PRIVATE EDGEPOSE_HAVE_BINPICK_VISION=1)
    if(TARGET edgepose_est_bin_picking_pnp)  # --method pnp (docs/bin-picking-pnp.md)
      target_link_libraries(edgepose PRIVATE edgepose::est_bin_picking_pnp)
      target_compile_definitions(edgepose PRIVATE EDGEPOSE_HAVE_BINPICK_PNP=1)
    endif()
  endif()
endif()
target_compile_definitions(edgepose PRIVATE
  EDGEPOSE_VERSION="${PROJECT_VERSION}" EDGEPOSE_ARCH="${CMAKE_SYSTEM_PROCESSOR}"
  EDGEPOSE_BACKENDS="${built_backends}")
edgepose_target_defaults(edgepose)
if(TARGET edgepose_est_planar_target AND EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  target_link_libraries(edgepose PRIVATE edgepose::est_planar_target edgepose_dep::opencv)
  target_compile_definitions(edgepose PRIVATE EDGEPOSE_HAVE_PLANAR_TARGET=1)
endif()
# edgepose calibrate (issue 5): chessboard intrinsics and hand-eye (tools/calibrate).
target_sources(edgepose PRIVATE src/cmd_calibrate.cpp)
if(TARGET edgepose_calibrate AND EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  target_link_libraries(edgepose PRIVATE edgepose::calibrate edgepose_dep::opencv)
  target_compile_definitions(edgepose PRIVATE EDGEPOSE_HAVE_CALIBRATE=1)
endif()
