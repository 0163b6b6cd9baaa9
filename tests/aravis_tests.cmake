# SPDX-License-Identifier: Apache-2.0
# Aravis GigE Vision tests, included from tests/CMakeLists.txt. Built only with the backend
# (EDGEPOSE_WITH_ARAVIS resolved on). The simulator tests run arv-fake-gv-camera-0.8 (package
# aravis-tools) on loopback inside a private network namespace that each binary enters in its
# own main() (integration/aravis_netns_main.cpp); without CAP_SYS_ADMIN they skip, saying why.
#   unit_aravis                 block-id gaps and the 16-bit wrap (no camera)
#   integration_aravis          rate/size, Basler and SFNC names, trigger, kill/restart, packet loss
#   contract_aravis_frame_source  the typed FrameSource contract
#   alloc_aravis                allocations per acquire/release after warm-up
if(NOT EDGEPOSE_HAVE_ARAVIS)
  return()
endif()

edgepose_test(unit_aravis LABEL unit SOURCES unit/aravis_block_id_tracker_test.cpp DEPS edgepose::hal_aravis)

# The simulator harness; its main() replaces gtest_main (linked first, so the linker takes it).
add_library(edgepose_aravis_sim STATIC ${CMAKE_CURRENT_SOURCE_DIR}/integration/aravis_sim.cpp)
target_include_directories(edgepose_aravis_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/integration)
target_link_libraries(edgepose_aravis_sim PUBLIC edgepose::hal_aravis edgepose_test_support)
edgepose_target_defaults(edgepose_aravis_sim)
set(aravis_main ${CMAKE_CURRENT_SOURCE_DIR}/integration/aravis_netns_main.cpp)

edgepose_test(integration_aravis LABEL integration
              SOURCES integration/aravis_frame_source_test.cpp ${aravis_main}
              DEPS edgepose::hal_aravis edgepose_aravis_sim)

edgepose_test(contract_aravis_frame_source LABEL contract
              SOURCES contract/aravis_frame_source_contract_test.cpp ${aravis_main}
              DEPS edgepose::hal_aravis edgepose_aravis_sim)
target_include_directories(contract_aravis_frame_source PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contract)

if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_aravis LABEL alloc
                SOURCES alloc/aravis_alloc_test.cpp ${aravis_main} $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::hal_aravis edgepose_aravis_sim Eigen3::Eigen)
  target_compile_definitions(alloc_aravis PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_aravis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_aravis PRIVATE -UNDEBUG)
endif()
