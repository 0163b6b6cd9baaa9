# SPDX-License-Identifier: Apache-2.0
# Bin-picking regression tests (issue 5), included from tests/CMakeLists.txt: OLS, t/F tails,
# stepwise AIC, model file and feature table (unit), the predictor's zero-allocation proof
# (alloc), and the CLI end to end with statsmodels as the oracle (integration; needs
# python3-statsmodels, and says SKIPPED loudly without it).
edgepose_test(unit_binpick LABEL unit
              SOURCES unit/binpick_ols_test.cpp unit/binpick_stepwise_test.cpp unit/binpick_model_test.cpp
              DEPS edgepose::est_bin_picking)

if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_binpick LABEL alloc SOURCES alloc/binpick_predict_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::est_bin_picking Eigen3::Eigen)
  target_compile_definitions(alloc_binpick PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_binpick PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_binpick PRIVATE -UNDEBUG)
endif()

find_package(nlohmann_json 3 REQUIRED)
set(binpick_cli_emulator "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 binpick_cli_emulator)
endif()
edgepose_test(integration_binpick_fit LABEL integration
              SOURCES integration/binpick_fit_test.cpp integration/cli_process.cpp
              DEPS edgepose::est_bin_picking edgepose_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(integration_binpick_fit PRIVATE EDGEPOSE_CLI_EMULATOR="${binpick_cli_emulator}")
target_include_directories(integration_binpick_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit ${CMAKE_CURRENT_SOURCE_DIR}/integration)
add_dependencies(integration_binpick_fit edgepose)

# The simulated cell end to end (render -> train -> locate against the renderer's exact poses)
# and the CLI's bad-input errors: needs the renderer (OpenCV imgcodecs). The default run uses 40
# training and 15 test views; bench_binpick_train (label bench, with EDGEPOSE_BUILD_BENCHMARKS,
# about two minutes on two cores) the brief's 150 and 50:
#   ctest --test-dir build/bench -L bench -R bench.BinpickCell -V
if(TARGET edgepose_binpick_sim AND TARGET edgepose_est_bin_picking_vision)
  edgepose_test(integration_binpick_train LABEL integration
                SOURCES integration/binpick_train_test.cpp integration/cli_process.cpp
                DEPS edgepose_test_support nlohmann_json::nlohmann_json)
  target_compile_definitions(integration_binpick_train PRIVATE EDGEPOSE_CLI_EMULATOR="${binpick_cli_emulator}")
  target_include_directories(integration_binpick_train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
  add_dependencies(integration_binpick_train edgepose)
endif()
if(EDGEPOSE_BUILD_BENCHMARKS AND TARGET edgepose_binpick_sim AND TARGET edgepose_est_bin_picking_vision)
  edgepose_test(bench_binpick_train LABEL bench PREFIX bench.
                SOURCES integration/binpick_train_test.cpp integration/cli_process.cpp
                DEPS edgepose_test_support nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_binpick_train PRIVATE EDGEPOSE_CLI_EMULATOR="${binpick_cli_emulator}"
                             BINPICK_TRAIN_COUNT=150 BINPICK_TEST_COUNT=50)
  target_include_directories(bench_binpick_train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
  add_dependencies(bench_binpick_train edgepose)
endif()
