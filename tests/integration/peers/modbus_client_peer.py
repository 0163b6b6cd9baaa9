#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""A Modbus master built on pymodbus 3.0 (Debian python3-pymodbus), driven by the C++ tests.

usage: modbus_client_peer.py tcp PORT | rtu DEVICE BAUD PARITY, then commands:
  read ADDR COUNT    -> "OK v1 v2 ..." or "EXC code"   (FC03, 0-based addresses)
  write ADDR VALUE   -> "OK" or "EXC code"             (FC06)
  writes ADDR V1 V2  -> "OK" or "EXC code"             (FC16)
One output line per command; "ERR text" when no response came.
"""
import sys

from pymodbus.client import ModbusSerialClient, ModbusTcpClient
from pymodbus.pdu import ExceptionResponse

UNIT = 1


def main(argv):
    if argv[1] == "tcp":
        client = ModbusTcpClient("127.0.0.1", port=int(argv[2]), timeout=2)
        rest = argv[3:]
    else:
        client = ModbusSerialClient(argv[2], baudrate=int(argv[3]), parity=argv[4], timeout=2)
        rest = argv[5:]
    if not client.connect():
        print("ERR connect")
        return 1
    i = 0
    while i < len(rest):
        cmd = rest[i]
        try:
            if cmd == "read":
                r = client.read_holding_registers(int(rest[i + 1]), int(rest[i + 2]), slave=UNIT)
                i += 3
            elif cmd == "write":
                r = client.write_register(int(rest[i + 1]), int(rest[i + 2]), slave=UNIT)
                i += 3
            elif cmd == "writes":
                r = client.write_registers(int(rest[i + 1]), [int(rest[i + 2]), int(rest[i + 3])], slave=UNIT)
                i += 4
            else:
                print("ERR unknown command " + cmd)
                return 2
        except Exception as e:  # pymodbus raises ModbusIOException on silence
            print("ERR " + type(e).__name__)
            continue
        if isinstance(r, ExceptionResponse):
            print("EXC %d" % r.exception_code)
        elif r.isError():
            print("ERR " + str(r).replace("\n", " "))
        elif cmd == "read":
            print("OK " + " ".join(str(v) for v in r.registers))
        else:
            print("OK")
    client.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
