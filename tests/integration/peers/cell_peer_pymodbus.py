#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""A PLC stand-in on pymodbus: reads an edgepose cell's register map (docs/register-map.md),
decodes the pose with pymodbus's own payload decoder, optionally drives the trigger handshake,
and writes one JSON line per result for the test to compare with the estimator's output.

Exit 0 when every step of the handshake behaved as documented; any deviation exits 1 with
one line saying which."""
import argparse
import json
import sys
import time

from pymodbus.client import ModbusTcpClient, ModbusSerialClient
from pymodbus.constants import Endian
from pymodbus.payload import BinaryPayloadDecoder

HEARTBEAT_IN, CONTROL, TRIGGER_ID = 0, 1, 2
MAGIC, ENCODING, STATE, STATUS, SEQUENCE, ACQ_ID, LATENCY, POSE = 4, 7, 9, 10, 12, 14, 20, 38
TRIGGER, RESULT_ACK = 1, 2
ST_BUSY, ST_RESULT_READY, ST_POSE_VALID, ST_TRIGGER_ACK = 2, 4, 8, 16
# (byteorder, wordorder) per word order code of the encoding register.
ORDERS = {0: (Endian.Big, Endian.Big), 1: (Endian.Big, Endian.Little),
          2: (Endian.Little, Endian.Big), 3: (Endian.Little, Endian.Little)}
ORDER_NAMES = {"abcd": 0, "cdab": 1, "badc": 2, "dcba": 3}


def fail(msg):
    print("peer: " + msg, file=sys.stderr)
    sys.exit(1)


class Cell:
    def __init__(self, client, unit, base):
        self.client, self.unit, self.base = client, unit, base
        self.count = ENCODING + 1  # until the encoding register says how long the map is

    def read(self, silence_ok=False):
        r = self.client.read_holding_registers(self.base, self.count, slave=self.unit)
        if r.isError():
            if silence_ok:
                return None
            fail("read failed: %s" % r)
        return r.registers

    def write(self, offset, value):
        r = self.client.write_register(self.base + offset, value, slave=self.unit)
        if r.isError():
            fail("write of offset %d failed: %s" % (offset, r))

    def wait(self, pred, what, timeout_s=5.0, silence_ok=False):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            m = self.read(silence_ok)
            if m is not None and pred(m):
                return m
            time.sleep(0.005)
        fail("timed out waiting for " + what)


def u32(regs, order):
    byteorder, wordorder = ORDERS[order]
    return BinaryPayloadDecoder.fromRegisters(regs, byteorder=byteorder, wordorder=wordorder).decode_32bit_uint()


def decode_pose(m):
    enc = m[ENCODING]
    rotation, fmt, order = enc & 7, (enc >> 5) & 3, (enc >> 8) & 3
    pos_dec, rot_dec = (enc >> 10) & 7, (enc >> 13) & 7
    count = 7 if rotation == 0 else 6
    byteorder, wordorder = ORDERS[order]
    words = 1 if fmt == 2 else 2
    values = []
    for i in range(count):
        regs = m[POSE + i * words: POSE + (i + 1) * words]
        d = BinaryPayloadDecoder.fromRegisters(regs, byteorder=byteorder, wordorder=wordorder)
        if fmt == 0:
            values.append(d.decode_32bit_float())
        else:
            raw = d.decode_32bit_int() if fmt == 1 else d.decode_16bit_int()
            values.append(raw / 10.0 ** (pos_dec if i < 3 else rot_dec))
    return values


def record(m):
    order = (m[ENCODING] >> 8) & 3
    return {"sequence": u32(m[SEQUENCE:SEQUENCE + 2], order), "status": m[STATUS], "acquisition_id": m[ACQ_ID],
            "latency_us": u32(m[LATENCY:LATENCY + 2], order), "pose_valid": bool(m[STATE] & ST_POSE_VALID),
            "values": decode_pose(m)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--port", type=int)
    ap.add_argument("--serial", help="RTU serial device instead of TCP")
    ap.add_argument("--baud", type=int, default=19200)
    ap.add_argument("--unit", type=int, default=1)
    ap.add_argument("--base", type=int, default=0)
    ap.add_argument("--order", choices=ORDER_NAMES, required=True, help="word order the board configured")
    ap.add_argument("--mode", choices=["continuous", "triggered"], required=True)
    ap.add_argument("--results", type=int, default=5)
    ap.add_argument("--out", required=True)
    ap.add_argument("--plc", action="store_true", help="client mode: the map is in a PLC that accepts any write")
    a = ap.parse_args()

    if a.serial:
        # Parity N on our end: pyserial refuses E/O on a Linux pty, which has no line to frame anyway.
        client = ModbusSerialClient(port=a.serial, baudrate=a.baud, parity="N", timeout=1)
    else:
        client = ModbusTcpClient("127.0.0.1", port=a.port, timeout=2)
    end = time.monotonic() + 10
    while not client.connect():
        if time.monotonic() > end:
            fail("cannot connect")
        time.sleep(0.05)
    cell = Cell(client, a.unit, a.base)
    # A serial line has no connection to wait for: until the board has started serving (its
    # estimator allocates its map first), requests go unanswered, as a PLC polling would see.
    m = cell.wait(lambda m: m[MAGIC] == 0x4550, "the map (magic 0x4550)", timeout_s=10.0, silence_ok=True)
    cell.count = POSE + 7 * (1 if (m[ENCODING] >> 5) & 3 == 2 else 2)  # docs/register-map.md
    if (m[ENCODING] >> 8) & 3 != ORDER_NAMES[a.order]:
        fail("encoding register says word order %d, board says %s" % ((m[ENCODING] >> 8) & 3, a.order))
    if not a.plc:
        # Read-only registers refuse writes with exception 02 (illegal data address).
        r = client.write_register(a.base + STATUS, 1, slave=a.unit)
        if not r.isError() or getattr(r, "exception_code", None) != 2:
            fail("a write to the status register was not refused with exception 02: %s" % r)

    out = open(a.out, "w")
    if a.mode == "continuous":
        seen = set()
        m = cell.wait(lambda m: m[STATE] & ST_POSE_VALID, "a valid pose")
        while len(seen) < a.results:
            m = cell.read()
            rec = record(m)
            if rec["pose_valid"] and rec["sequence"] not in seen:
                seen.add(rec["sequence"])
                out.write(json.dumps(rec) + "\n")
            time.sleep(0.01)
    else:
        cell.write(CONTROL, 0)
        for i in range(a.results):
            trigger_id = 100 + i
            cell.write(TRIGGER_ID, trigger_id)
            cell.write(CONTROL, TRIGGER)
            m = cell.wait(lambda m: m[STATE] & ST_RESULT_READY and m[ACQ_ID] == trigger_id, "result %d" % trigger_id)
            if not m[STATE] & ST_TRIGGER_ACK:
                fail("TRIGGER_ACK not set while TRIGGER is high")
            if m[STATE] & ST_BUSY:
                fail("BUSY still set with the result ready")
            out.write(json.dumps(record(m)) + "\n")
            cell.write(CONTROL, TRIGGER | RESULT_ACK)
            cell.wait(lambda m: not m[STATE] & ST_RESULT_READY, "RESULT_READY to drop after the ack")
            cell.write(CONTROL, 0)
            cell.wait(lambda m: not m[STATE] & ST_TRIGGER_ACK, "TRIGGER_ACK to drop")
            cell.write(HEARTBEAT_IN, i + 1)
    out.close()
    client.close()


if __name__ == "__main__":
    main()
