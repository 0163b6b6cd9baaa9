# SPDX-License-Identifier: Apache-2.0
# Aravis GigE Vision tests, included from tests/CMakeLists.txt. Built only with the backend
# (EDGEPOSE_WITH_ARAVIS resolved on). The simulator tests run arv-fake-gv-camera-0.8 (package
# aravis-tools) on loopback inside a private network namespace that each binary enters in its
# own main() (integration/aravis_netns_main.cpp); without CAP_SYS_ADMIN they skip, saying why.
#   unit_aravis                 block-id gaps and the 16-bit wrap; the GVCP reader against a UDP peer
#   integration_aravis          rate/size, Basler and SFNC names, trigger, kill/restart, packet loss
#   contract_aravis_frame_source  the typed FrameSource contract
#   alloc_aravis                allocations per acquire/release after warm-up
if(NOT EDGEPOSE_HAVE_ARAVIS)
  return()
endif()
find_package(Threads REQUIRED)

edgepose_test(unit_aravis LABEL unit SOURCES unit/aravis_block_id_tracker_test.cpp unit/aravis_gvcp_client_test.cpp
              DEPS edgepose::hal_aravis Threads::Threads)

# The simulator harness, linked into each simulator binary with its own main().
add_library(edgepose_aravis_sim STATIC ${CMAKE_CURRENT_SOURCE_DIR}/integration/aravis_sim.cpp)
target_include_directories(edgepose_aravis_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/integration)
target_link_libraries(edgepose_aravis_sim PUBLIC edgepose::hal_aravis edgepose_test_support)
edgepose_target_defaults(edgepose_aravis_sim)

# edgepose_test's shape, with two differences: main() is integration/aravis_netns_main.cpp (it
# enters the network namespace before gtest starts), and the tests RUN_SERIAL. The simulator
# never resends a lost packet, so CPU contention from parallel tests shows up as incomplete
# frames; alone, the run is clean (each binary has its own namespace, so ports never clash).
function(edgepose_aravis_sim_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/integration/aravis_netns_main.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} edgepose_aravis_sim GTest::gtest GTest::gmock)
  target_compile_definitions(${name} PRIVATE EDGEPOSE_TEST_DATA_DIR="${EDGEPOSE_TEST_DATA_DIR}")
  edgepose_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${ARG_LABEL} RUN_SERIAL TRUE
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

edgepose_aravis_sim_test(integration_aravis LABEL integration
                         SOURCES integration/aravis_frame_source_test.cpp DEPS edgepose::hal_aravis)

edgepose_aravis_sim_test(contract_aravis_frame_source LABEL contract
                         SOURCES contract/aravis_frame_source_contract_test.cpp DEPS edgepose::hal_aravis)
target_include_directories(contract_aravis_frame_source PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contract)

if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_aravis_sim_test(alloc_aravis LABEL alloc
                           SOURCES alloc/aravis_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                           DEPS edgepose::hal_aravis Eigen3::Eigen)
  target_compile_definitions(alloc_aravis PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_aravis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_aravis PRIVATE -UNDEBUG)
endif()
