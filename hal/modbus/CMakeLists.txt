# SPDX-License-Identifier: Apache-2.0
# Modbus transports. Always built (POSIX only): the request validator, the register bank and the
# TCP server, which answers requests itself. With libmodbus (EDGEPOSE_WITH_LIBMODBUS): the RTU
# server (libmodbus opens and sets up the serial line) and the TCP client (PLC mode).
edgepose_library(hal_modbus
  SOURCES src/modbus_request.cpp src/register_bank.cpp src/modbus_tcp_server.cpp
  PUBLIC_DEPS edgepose::hal)

if(EDGEPOSE_HAVE_LIBMODBUS)
  edgepose_library(hal_libmodbus
    SOURCES src/modbus_rtu_server.cpp src/modbus_tcp_client.cpp
    PUBLIC_DEPS edgepose::hal_modbus
    PRIVATE_DEPS edgepose_dep::libmodbus)
  edgepose_backend_note(LIBMODBUS "Modbus RTU server and TCP client (hal_libmodbus)")
endif()
