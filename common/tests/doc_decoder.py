#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A gatecan decoder written from docs/protocol.md alone (not generated from the C++ header).

Usage: doc_decoder.py VECTORS_FILE
Decodes every candump frame of the golden-vector file, checks DLC, layout version, CRC-8 and
enumeration ranges as the document says, prints the canonical text and compares it with the
text the C++ side wrote next to the frame. Exit status 0 when all agree.
"""
import sys

# (name, id, dlc, data_id, fields); a field is (name, byte, bit, bits, signed, enum_range or None)
MESSAGES = [
    ("GateEvent", 0x0A0, 8, 0x40A0, [("event", 2, 0, 8, False, range(1, 11)),
                                     ("detail", 3, 0, 8, False, None),
                                     ("value", 4, 0, 32, False, None)]),
    ("GateCommand", 0x0C0, 8, 0x40C0, [("command", 2, 0, 8, False, range(1, 10)),
                                       ("sequence", 3, 0, 8, False, None),
                                       ("arg", 4, 0, 32, False, None)]),
    ("OnboardHeartbeat", 0x0D0, 8, 0x40D0, [("phase", 2, 0, 8, False, range(0, 10)),
                                            ("flags", 3, 0, 8, False, None),
                                            ("onboard_time_ms", 4, 0, 32, False, None)]),
    ("ParamSet", 0x0E0, 8, 0x40E0, [("index", 2, 0, 8, False, None),
                                    ("sequence", 3, 0, 8, False, None),
                                    ("value", 4, 0, 32, True, None)]),
    ("ParamGet", 0x0E1, 4, 0x40E1, [("index", 2, 0, 8, False, None),
                                    ("sequence", 3, 0, 8, False, None)]),
    ("ParamAck", 0x0F0, 8, 0x40F0, [("index", 2, 0, 8, False, None),
                                    ("status", 3, 0, 4, False, range(0, 5)),
                                    ("sequence", 3, 4, 4, False, None),
                                    ("value", 4, 0, 32, True, None)]),
    ("GateStatus", 0x100, 8, 0x4100, [("state", 2, 0, 8, False, range(0, 7)),
                                      ("flags", 3, 0, 8, False, None),
                                      ("faults", 4, 0, 8, False, None),
                                      ("force_cN", 5, 0, 16, True, None),
                                      ("servo_halfdeg", 7, 0, 8, False, None)]),
    ("GateTime", 0x101, 8, 0x4101, [("gate_time_us", 2, 0, 32, False, None),
                                    ("loop_max_us", 6, 0, 16, False, None)]),
    ("GateCounters", 0x110, 7, 0x4110, [("index", 2, 0, 8, False, range(0, 16)),
                                        ("value", 3, 0, 32, False, None)]),
    ("GateInfo", 0x120, 8, 0x4120, [("page", 2, 0, 8, False, range(0, 6)),
                                    ("value", 3, 0, 32, False, None),
                                    ("extra", 7, 0, 8, False, None)]),
    ("BenchLoadCell", 0x140, 8, 0x4140, [("raw_counts", 2, 0, 32, True, None),
                                         ("sample_seq", 6, 0, 16, False, None)]),
]
BY_ID = {m[1]: m for m in MESSAGES}


def crc8_j1850(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def decode(can_id, data):
    """Returns the canonical text, or raises ValueError naming the rejection class."""
    if can_id not in BY_ID:
        raise ValueError("unknown ID")
    name, _, dlc, data_id, fields = BY_ID[can_id]
    if len(data) != dlc:
        raise ValueError("wrong DLC")
    if data[1] >> 4 != 1:
        raise ValueError("unknown layout version")
    if crc8_j1850(bytes([data_id & 0xFF, data_id >> 8]) + data[1:]) != data[0]:
        raise ValueError("bad CRC")
    whole = int.from_bytes(bytes(data) + bytes(8 - len(data)), "little")
    out = [name, "counter=%d" % (data[1] & 0x0F)]
    for fname, byte, bit, bits, signed, enum in fields:
        raw = (whole >> (byte * 8 + bit)) & ((1 << bits) - 1)
        if signed and raw & (1 << (bits - 1)):
            raw -= 1 << bits
        if enum is not None and raw not in enum:
            raise ValueError("field out of range: %s=%d" % (fname, raw))
        out.append("%s=%d" % (fname, raw))
    return " ".join(out)


def main(path):
    assert crc8_j1850(b"123456789") == 0x4B, "CRC-8 check value"
    passed = failed = 0
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            frame, expected = line.split("  ", 1)
            can_id, hexdata = frame.split("#")
            got = decode(int(can_id, 16), bytes.fromhex(hexdata))
            if got == expected:
                passed += 1
            else:
                failed += 1
                print("MISMATCH %s\n  doc decoder: %s\n  C++:         %s" % (frame, got, expected))
    # The rejection classes of the document, on a known-good frame.
    good = bytes.fromhex("3E10010178563412")
    for mutate, cls in [(lambda d: d[:7], "wrong DLC"), (lambda d: d[:1] + bytes([0x20]) + d[2:], "unknown layout version"),
                        (lambda d: d[:5] + bytes([d[5] ^ 1]) + d[6:], "bad CRC")]:
        try:
            decode(0x0C0, mutate(good))
            failed += 1
            print("accepted a frame that should fail with", cls)
        except ValueError as e:
            if str(e).startswith(cls):
                passed += 1
            else:
                failed += 1
                print("rejected with %r, expected %r" % (str(e), cls))
    if passed == 0:
        failed += 1
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
