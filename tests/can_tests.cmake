# SPDX-License-Identifier: Apache-2.0
# CAN tests, included from tests/CMakeLists.txt: codec golden vectors and the DBC check (unit).
edgepose_test(unit_can_codec LABEL unit SOURCES unit/can_pose_codec_test.cpp unit/can_dbc_test.cpp
              DEPS edgepose::hal_codec)

# Transports (hal/socketcan): UdpCanBus and CanPoseSink always; SocketCanBus where the build has it.
edgepose_test(unit_can_transport LABEL unit SOURCES unit/can_udp_bus_test.cpp unit/can_pose_sink_test.cpp
              DEPS edgepose::hal_socketcan edgepose::hal_mock)
edgepose_test(contract_can_live_bus LABEL contract SOURCES contract/can_live_bus_contract_test.cpp
              DEPS edgepose::hal_socketcan)
