# SPDX-License-Identifier: Apache-2.0
# Benchmarks against peers in the same process (ctest -L bench). Needs PCL 1.13 (libpcl-dev,
# 273 Debian packages): tools/bench/run_registration_bench.sh installs it and runs this.
# PCL's own package config drags in VTK, whose Debian config wants MPI targets that a
# --no-install-recommends install lacks, so the few PCL libraries used are found directly.
find_path(PCL_INCLUDE_DIR pcl/registration/icp.h PATH_SUFFIXES pcl-1.13 REQUIRED)
foreach(m common registration features kdtree search filters sample_consensus)
  find_library(PCL_${m}_LIBRARY pcl_${m} REQUIRED)
  list(APPEND pcl_libs ${PCL_${m}_LIBRARY})
endforeach()
find_library(FLANN_CPP_LIBRARY flann_cpp REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
add_executable(bench_registration registration_bench.cpp)
target_link_libraries(bench_registration PRIVATE edgepose::est_registration edgepose_test_support ${pcl_libs}
                      ${FLANN_CPP_LIBRARY} ${LZ4_LIBRARY})
target_include_directories(bench_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIR})
add_test(NAME bench_registration COMMAND bench_registration)
set_tests_properties(bench_registration PROPERTIES LABELS bench TIMEOUT 600)

# Tunnel-sequence odometry against PCL (tools/bench/run_tunnel_bench.sh). The ATE alignment is
# the CLI's eval-traj code (tools/edgepose/src/trajectory_metrics.cpp), compiled in unchanged.
add_executable(bench_tunnel_odometry tunnel_odometry_bench.cpp ${PROJECT_SOURCE_DIR}/tools/edgepose/src/trajectory_metrics.cpp)
target_link_libraries(bench_tunnel_odometry PRIVATE edgepose::est_lidar_odometry edgepose::tunnel_sim ${pcl_libs}
                      ${FLANN_CPP_LIBRARY} ${LZ4_LIBRARY})
target_include_directories(bench_tunnel_odometry PRIVATE ${PROJECT_SOURCE_DIR}/tools/edgepose/src)
target_include_directories(bench_tunnel_odometry SYSTEM PRIVATE ${PCL_INCLUDE_DIR})
add_test(NAME bench_tunnel_odometry COMMAND bench_tunnel_odometry)
set_tests_properties(bench_tunnel_odometry PROPERTIES LABELS bench TIMEOUT 1200 ENVIRONMENT OMP_NUM_THREADS=1)
