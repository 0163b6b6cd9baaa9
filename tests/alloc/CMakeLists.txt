# SPDX-License-Identifier: Apache-2.0
# Fixed-memory proofs: a counting allocator linked into each binary (ctest -L alloc).
add_library(edgepose_alloc_counter STATIC alloc_counter.cpp)
target_include_directories(edgepose_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edgepose_alloc_counter PUBLIC Eigen3::Eigen)
target_compile_definitions(edgepose_alloc_counter PUBLIC EIGEN_RUNTIME_NO_MALLOC)
edgepose_target_defaults(edgepose_alloc_counter)

# The replaced operators must win over libstdc++'s: link the counter as an object, not an archive member
# that the linker might skip.
edgepose_test(alloc_harness LABEL alloc SOURCES alloc_counter_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
              DEPS Eigen3::Eigen)
target_compile_definitions(alloc_harness PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(alloc_harness PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

edgepose_test(alloc_hot_paths LABEL alloc SOURCES hot_path_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
              DEPS edgepose::hal_mock edgepose::hal_replay edgepose::est_scan_centroid edgepose_test_support)
target_compile_definitions(alloc_hot_paths PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(alloc_hot_paths PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Eigen checks is_malloc_allowed with eigen_assert, which NDEBUG switches off: keep asserts on here.
target_compile_options(alloc_harness PRIVATE -UNDEBUG)
target_compile_options(alloc_hot_paths PRIVATE -UNDEBUG)

edgepose_test(alloc_odometry LABEL alloc SOURCES odometry_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
              DEPS edgepose::est_lidar_odometry edgepose::tunnel_sim edgepose_test_support)
target_compile_definitions(alloc_odometry PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(alloc_odometry PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(alloc_odometry PRIVATE -UNDEBUG)

edgepose_test(alloc_cell_outputs LABEL alloc SOURCES cell_outputs_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
              DEPS edgepose::runtime edgepose::hal_mock edgepose_modbus_test_peer Eigen3::Eigen)
target_compile_definitions(alloc_cell_outputs PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(alloc_cell_outputs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(alloc_cell_outputs PRIVATE -UNDEBUG)
