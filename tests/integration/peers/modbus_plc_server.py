#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""A stand-in PLC: a pymodbus 3.0 TCP server on 127.0.0.1:PORT with COUNT holding registers,
register i preset to 1000 + i. zero_mode=True, because with pymodbus 3.0's default
(zero_mode=False) a request for address N is served from index N + 1 (PLATFORM.md).

usage: modbus_plc_server.py PORT COUNT
"""
import sys

from pymodbus.datastore import ModbusSequentialDataBlock, ModbusServerContext, ModbusSlaveContext
from pymodbus.server import StartTcpServer


def main(argv):
    port, count = int(argv[1]), int(argv[2])
    block = ModbusSequentialDataBlock(0, [1000 + i for i in range(count)])
    store = ModbusSlaveContext(hr=block, zero_mode=True)
    context = ModbusServerContext(slaves={1: store}, single=False)
    StartTcpServer(context=context, address=("127.0.0.1", port))


if __name__ == "__main__":
    main(sys.argv)
