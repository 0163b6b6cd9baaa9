# SPDX-License-Identifier: Apache-2.0
# Estimators depend on hal/core only (ARCHITECTURE.md, rule 1).
add_library(edgepose_est_scan_centroid scan_centroid/src/scan_centroid.cpp)
add_library(edgepose::est_scan_centroid ALIAS edgepose_est_scan_centroid)
target_include_directories(edgepose_est_scan_centroid PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/scan_centroid/include>)
target_link_libraries(edgepose_est_scan_centroid PUBLIC edgepose::core)
edgepose_target_defaults(edgepose_est_scan_centroid)
