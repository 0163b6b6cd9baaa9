# SPDX-License-Identifier: Apache-2.0
# End-to-end tests of the edgepose binary (ctest -L integration). Under cross-compilation the
# CLI is started through the same emulator as the tests.
set(cli_emulator "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 cli_emulator)
endif()
edgepose_test(integration_cli LABEL integration SOURCES cli_test.cpp cli_process.cpp DEPS edgepose_test_support)
target_compile_definitions(integration_cli PRIVATE EDGEPOSE_CLI_EMULATOR="${cli_emulator}")
add_dependencies(integration_cli edgepose)
edgepose_test(integration_odometry_cli LABEL integration SOURCES odometry_cli_test.cpp cli_process.cpp DEPS edgepose_test_support)
target_compile_definitions(integration_odometry_cli PRIVATE EDGEPOSE_CLI_EMULATOR="${cli_emulator}")
add_dependencies(integration_odometry_cli edgepose)
edgepose_test(integration_bus_monitor LABEL integration SOURCES bus_monitor_test.cpp cli_process.cpp
              DEPS edgepose_test_support edgepose::runtime)
target_compile_definitions(integration_bus_monitor PRIVATE EDGEPOSE_CLI_EMULATOR="${cli_emulator}")
add_dependencies(integration_bus_monitor edgepose)
