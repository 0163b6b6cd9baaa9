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
