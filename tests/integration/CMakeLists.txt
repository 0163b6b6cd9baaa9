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
if(EDGEPOSE_HAVE_LIBMODBUS)
  # pymodbus, mbpoll and socat against `edgepose run` (tools/setup/host_packages.txt).
  find_package(nlohmann_json 3 REQUIRED)
  edgepose_test(integration_robot_cell LABEL integration SOURCES robot_cell_test.cpp cli_process.cpp
                DEPS edgepose::hal_codec edgepose_modbus_test_peer edgepose_test_support nlohmann_json::nlohmann_json)
  target_compile_definitions(integration_robot_cell PRIVATE EDGEPOSE_CLI_EMULATOR="${cli_emulator}"
                             EDGEPOSE_CELL_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}")
  if(cli_emulator)
    target_compile_definitions(integration_robot_cell PRIVATE EDGEPOSE_CELL_TEST_UNDER_EMULATION)
  endif()
  add_dependencies(integration_robot_cell edgepose)
endif()
edgepose_test(integration_bus_monitor LABEL integration SOURCES bus_monitor_test.cpp cli_process.cpp
              DEPS edgepose_test_support edgepose::runtime edgepose_modbus_test_peer)
target_compile_definitions(integration_bus_monitor PRIVATE EDGEPOSE_CLI_EMULATOR="${cli_emulator}")
add_dependencies(integration_bus_monitor edgepose)
