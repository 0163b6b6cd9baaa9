# SPDX-License-Identifier: Apache-2.0
# CAN tests, included from tests/CMakeLists.txt: codec golden vectors and the DBC check (unit).
edgepose_test(unit_can_codec LABEL unit SOURCES unit/can_pose_codec_test.cpp unit/can_dbc_test.cpp
              DEPS edgepose::hal_codec)

# Transports (hal/socketcan): UdpCanBus and CanPoseSink always; SocketCanBus where the build has it.
edgepose_test(unit_can_transport LABEL unit SOURCES unit/can_udp_bus_test.cpp unit/can_pose_sink_test.cpp
              DEPS edgepose::hal_socketcan edgepose::hal_mock)
edgepose_test(contract_can_live_bus LABEL contract SOURCES contract/can_live_bus_contract_test.cpp
              DEPS edgepose::hal_socketcan)

if(EDGEPOSE_BUILD_ALLOC_TESTS)
  edgepose_test(alloc_can LABEL alloc SOURCES alloc/can_transport_alloc_test.cpp $<TARGET_OBJECTS:edgepose_alloc_counter>
                DEPS edgepose::hal_socketcan edgepose::hal_mock Eigen3::Eigen)
  target_compile_definitions(alloc_can PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_include_directories(alloc_can PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alloc)
  target_compile_options(alloc_can PRIVATE -UNDEBUG)
endif()

# SocketCAN in a qemu VM (label integration, about 20 s): tests/vm/run_in_can_vm.sh boots a Debian
# kernel with vcan0 and runs can_vcan_tests and the live-bus contract there; the host test then
# decodes the candump capture with docs/edgepose.dbc. Needs qemu-system-x86 and busybox-static;
# the kernel package is fetched with apt-get download and cached in build/<preset>/can-vm.
if(EDGEPOSE_HAVE_SOCKETCAN)
  add_executable(can_vcan_tests integration/can_vcan_test.cpp)
  target_include_directories(can_vcan_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
  target_link_libraries(can_vcan_tests PRIVATE edgepose::hal_socketcan GTest::gtest GTest::gtest_main)
  edgepose_target_defaults(can_vcan_tests)
  # The VM is x86-64 and runs the tests in a chroot onto the host's /usr: a cross build's
  # binaries cannot run there, so only the host build registers it (the SocketCAN code is the
  # same source on every architecture; the aarch64 build compiles it and can_vcan_tests).
  if(NOT CMAKE_CROSSCOMPILING)
    edgepose_test(integration_can_vm LABEL integration SOURCES integration/can_vm_test.cpp DEPS edgepose::hal_codec)
    target_include_directories(integration_can_vm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
    target_compile_definitions(integration_can_vm PRIVATE
      EDGEPOSE_CAN_VM_CACHE="${CMAKE_BINARY_DIR}/can-vm"
      EDGEPOSE_CAN_VCAN_TESTS="$<TARGET_FILE:can_vcan_tests>"
      EDGEPOSE_CAN_CONTRACT_TESTS="$<TARGET_FILE:contract_can_live_bus>")
    add_dependencies(integration_can_vm can_vcan_tests contract_can_live_bus)
  endif()
endif()
