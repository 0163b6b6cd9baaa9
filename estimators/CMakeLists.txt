# SPDX-License-Identifier: Apache-2.0
# Estimators depend on hal/core only (ARCHITECTURE.md, rule 1).

# edgepose_estimator(<name> <folder> SOURCES ... [DEPS ...]): edgepose_est_<name> with alias.
function(edgepose_estimator name folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND ${folder}/src/)
  add_library(edgepose_est_${name} ${ARG_SOURCES})
  add_library(edgepose::est_${name} ALIAS edgepose_est_${name})
  target_include_directories(edgepose_est_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${folder}/include>)
  target_link_libraries(edgepose_est_${name} PUBLIC edgepose::core ${ARG_DEPS})
  edgepose_target_defaults(edgepose_est_${name})
endfunction()

edgepose_estimator(scan_centroid scan_centroid SOURCES scan_centroid.cpp)
edgepose_estimator(registration registration
  SOURCES se3.cpp voxel_hash_index.cpp voxel_grid.cpp scan_normals.cpp voxel_map.cpp robust_kernel.cpp degeneracy.cpp constraint_probe.cpp
          iteration_cycle.cpp nearest_cache.cpp icp.cpp)
edgepose_estimator(lidar_odometry lidar_odometry
  SOURCES adaptive_threshold.cpp deskew.cpp lidar_odometry.cpp DEPS edgepose::est_registration)
# The per-sweep hot path (nearest neighbours, normals, Gauss-Newton sums) at -O3, where GCC
# inlines Eigen's fixed-size products that -O2 leaves as calls (docs/lidar-odometry.md, Speed).
foreach(hot edgepose_est_registration edgepose_est_lidar_odometry)
  target_compile_options(${hot} PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
endforeach()
# Bin picking (issue 5): OLS with stepwise AIC selection and the on-board linear pose model.
find_package(nlohmann_json 3 REQUIRED)  # the model file; Debian nlohmann-json3-dev
edgepose_estimator(bin_picking bin_picking
  SOURCES distributions.cpp ols.cpp stepwise_aic.cpp feature_table.cpp linear_pose_model.cpp
  DEPS Eigen3::Eigen)
target_link_libraries(edgepose_est_bin_picking PRIVATE nlohmann_json::nlohmann_json)
# The block's image variables (segmentation, sides, corners): OpenCV core + imgproc.
if(TARGET edgepose_dep::opencv)
  edgepose_estimator(bin_picking_vision bin_picking SOURCES block_features.cpp
    DEPS edgepose::est_bin_picking edgepose_dep::opencv)
endif()
add_subdirectory(grasp/planar_target)
# Model-based bin picking (issue 5): top-face edges + IPPE/LM through planar_target's pose code.
if(TARGET edgepose_est_planar_target)
  edgepose_estimator(bin_picking_pnp bin_picking
    SOURCES block_edges.cpp block_pose.cpp block_pose_frames.cpp DEPS edgepose::est_planar_target Eigen3::Eigen)
endif()
