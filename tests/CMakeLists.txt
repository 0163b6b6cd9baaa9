# SPDX-License-Identifier: Apache-2.0
find_package(GTest REQUIRED)
include(GoogleTest)

# Real sensor data shared beside the checkout (CI has it at the same relative path).
get_filename_component(EDGEPOSE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(EDGEPOSE_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# edgepose_test(<name> LABEL <label> SOURCES ... DEPS ...)
# One GTest binary, discovered at test time (works under CMAKE_CROSSCOMPILING_EMULATOR).
function(edgepose_test name)
  cmake_parse_arguments(ARG "" "LABEL;PREFIX" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    EDGEPOSE_SHARED_DATA_DIR="${EDGEPOSE_SHARED_DATA_DIR}"
    EDGEPOSE_TEST_DATA_DIR="${EDGEPOSE_TEST_DATA_DIR}"
    EDGEPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EDGEPOSE_CLI="$<TARGET_FILE:edgepose>")
  edgepose_target_defaults(${name})
  # PREFIX keeps two builds of one test source apart: ctest sets properties by test name.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${ARG_LABEL}
                       TEST_PREFIX "${ARG_PREFIX}" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

# Fixtures shared by the suites: scratch folders and writers for the replay formats.
add_library(edgepose_test_support STATIC support/test_files.cpp)
target_include_directories(edgepose_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(edgepose_test_support PUBLIC edgepose::hal_replay)
target_compile_definitions(edgepose_test_support PRIVATE EDGEPOSE_SHARED_DATA_DIR="${EDGEPOSE_SHARED_DATA_DIR}")
edgepose_target_defaults(edgepose_test_support)

add_subdirectory(unit)
add_subdirectory(contract)
# The allocation tests replace malloc and operator new, which sanitizers also do: turn them
# off for ASan/TSan builds.
option(EDGEPOSE_BUILD_ALLOC_TESTS "Build the allocation-counting tests (off for sanitizer builds)" ON)
if(EDGEPOSE_BUILD_ALLOC_TESTS)
  add_subdirectory(alloc)
endif()
add_subdirectory(integration)
include(tunnel_sim_tests.cmake)
include(lidar_tests.cmake)
include(codec_tests.cmake)
# Robot-cell areas, each with its own list when present.
foreach(area modbus can mavlink aravis)
  include(${area}_tests.cmake OPTIONAL)
endforeach()
include(binpick_tests.cmake)

# Peer benchmarks stay out of the default run (they need PCL, and speed is not a unit test).
option(EDGEPOSE_BUILD_BENCHMARKS "Build the peer benchmarks (label bench; needs libpcl-dev)" OFF)
if(EDGEPOSE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
include(planar_target_tests.cmake)
include(runner_camera_tests.cmake)
include(calibrate_tests.cmake)
include(binpick_pnp_tests.cmake)
