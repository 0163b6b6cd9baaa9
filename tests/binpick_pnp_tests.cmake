# SPDX-License-Identifier: Apache-2.0
# Model-based bin-picking pose tests (issue 5), included from tests/CMakeLists.txt when the
# estimator is built (it needs OpenCV): analytic scenes (unit), fixed memory (alloc).
if(NOT TARGET edgepose_est_bin_picking_pnp)
  return()
endif()
edgepose_test(unit_binpick_pnp LABEL unit
              SOURCES unit/binpick_pnp_test.cpp
              DEPS edgepose::est_bin_picking_pnp edgepose::hal_mock edgepose_test_support)

if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_binpick_pnp LABEL alloc SOURCES alloc/binpick_pnp_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::est_bin_picking_pnp Eigen3::Eigen)
  target_compile_definitions(alloc_binpick_pnp PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_binpick_pnp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_options(alloc_binpick_pnp PRIVATE -UNDEBUG)
endif()

# On the simulated cell (tools/binpick_sim, when built): the issue's targets on rendered images.
if(TARGET edgepose_binpick_sim)
  edgepose_test(integration_binpick_pnp_cell LABEL integration
                SOURCES integration/binpick_pnp_cell_test.cpp
                DEPS edgepose::est_bin_picking_pnp edgepose::binpick_sim)
endif()

# The CLI end to end: `edgepose binpick render`, then `binpick locate --method pnp` (started
# through the cross emulator when there is one, as integration/ does).
if(TARGET edgepose_binpick_sim AND EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  find_package(nlohmann_json 3 REQUIRED)
  set(binpick_pnp_cli_emulator "")
  if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
    list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 binpick_pnp_cli_emulator)
  endif()
  edgepose_test(integration_binpick_pnp_cli LABEL integration
                SOURCES integration/binpick_pnp_cli_test.cpp integration/cli_process.cpp
                DEPS edgepose::binpick_sim edgepose_test_support edgepose_dep::opencv nlohmann_json::nlohmann_json)
  target_include_directories(integration_binpick_pnp_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
  target_compile_definitions(integration_binpick_pnp_cli PRIVATE EDGEPOSE_CLI_EMULATOR="${binpick_pnp_cli_emulator}")
  add_dependencies(integration_binpick_pnp_cli edgepose)
endif()
