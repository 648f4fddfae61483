#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A gatecan decoder and receiver written from docs/protocol.md alone (not generated from the C++).

Usage: doc_decoder.py VECTORS_FILE
Checks the golden-vector file (common/golden/gatecan_vectors.txt) as the document says:
  - good frames: DLC, layout version, CRC-8 (request frames: over the freshness value
    reconstructed from the gate clock), enumeration ranges; prints the canonical text and
    compares it with the text the C++ side wrote next to the frame;
  - negative vectors ("!"): each must be rejected with the class written next to it;
  - the sequence ("~"): one receiver on the gate side judges the frames in order (alive counter
    rules for counter-judged messages, freshness rules for request frames).
Exit status 0 when all agree.
"""
import sys

# (name, id, dlc, data_id, direction, request, max_delta, fields);
# a field is (name, byte, bit, bits, signed, enum_range or None)
G2O, O2G = "G2O", "O2G"
MESSAGES = [
    ("GateEvent", 0x0A0, 8, 0x40A0, G2O, False, 15, [("event", 2, 0, 8, False, range(1, 11)),
                                                   ("detail", 3, 0, 8, False, None),
                                                   ("value", 4, 0, 32, False, None)]),
    ("GateCommand", 0x0C0, 8, 0x40C0, O2G, True, 15, [("command", 2, 0, 8, False, range(1, 11)),
                                                     ("freshness_lo", 3, 0, 8, False, None),
                                                     ("arg", 4, 0, 32, False, None)]),
    ("OnboardHeartbeat", 0x0D0, 8, 0x40D0, O2G, False, 5, [("phase", 2, 0, 8, False, range(0, 10)),
                                                         ("flags", 3, 0, 8, False, None),
                                                         ("onboard_time_ms", 4, 0, 32, False, None)]),
    ("ParamSet", 0x0E0, 8, 0x40E0, O2G, True, 15, [("index", 2, 0, 8, False, None),
                                                  ("freshness_lo", 3, 0, 8, False, None),
                                                  ("value", 4, 0, 32, True, None)]),
    ("ParamGet", 0x0E1, 4, 0x40E1, O2G, False, 15, [("index", 2, 0, 8, False, None),
                                                   ("sequence", 3, 0, 8, False, None)]),
    ("ParamAck", 0x0F0, 8, 0x40F0, G2O, False, 15, [("index", 2, 0, 8, False, None),
                                                   ("status", 3, 0, 4, False, range(0, 5)),
                                                   ("sequence", 3, 4, 4, False, None),
                                                   ("value", 4, 0, 32, True, None)]),
    ("GateStatus", 0x100, 8, 0x4100, G2O, False, 5, [("state", 2, 0, 8, False, range(0, 7)),
                                                    ("flags", 3, 0, 8, False, None),
                                                    ("faults", 4, 0, 8, False, None),
                                                    ("force_cN", 5, 0, 16, True, None),
                                                    ("servo_halfdeg", 7, 0, 8, False, None)]),
    ("GateTime", 0x101, 8, 0x4101, G2O, False, 5, [("gate_time_us", 2, 0, 32, False, None),
                                                  ("loop_max_us", 6, 0, 16, False, None)]),
    ("GateCounters", 0x110, 7, 0x4110, G2O, False, 5, [("index", 2, 0, 8, False, range(0, 16)),
                                                      ("value", 3, 0, 32, False, None)]),
    ("GateInfo", 0x120, 8, 0x4120, G2O, False, 15, [("page", 2, 0, 8, False, range(0, 6)),
                                                   ("value", 3, 0, 32, False, None),
                                                   ("extra", 7, 0, 8, False, None)]),
    ("BenchLoadCell", 0x140, 8, 0x4140, O2G, False, 5, [("raw_counts", 2, 0, 32, True, None),
                                                       ("sample_seq", 6, 0, 16, False, None)]),
]
BY_ID = {m[1]: m for m in MESSAGES}
LAYOUT_VERSION = 2
TICK_SHIFT = 14          # one freshness tick = 2^14 us
MAX_AGE, MAX_LEAD = 15, 6  # ticks


def crc8_j1850(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def fv_of(gate_time_us):
    return (gate_time_us >> TICK_SHIFT) & 0xFFFF


def reconstruct(stamp, now_fv):
    """The FV with low byte `stamp` nearest the gate clock's FV: now - 128 .. now + 127."""
    d = (stamp - (now_fv & 0xFF)) & 0xFF
    if d >= 128:
        d -= 256
    return (now_fv + d) & 0xFFFF, d


class Rejected(Exception):
    pass


def check(can_id, data, gate_time_us, receiver_dir=None):
    """Returns (message, text, d) or raises Rejected with the document's class name."""
    if can_id not in BY_ID:
        raise Rejected("unknown ID")
    msg = BY_ID[can_id]
    name, _, dlc, data_id, direction, request, _, fields = msg
    if receiver_dir is not None and direction != receiver_dir:
        raise Rejected("unknown ID")
    if len(data) != dlc:
        raise Rejected("wrong DLC")
    if data[1] >> 4 != LAYOUT_VERSION:
        raise Rejected("unknown layout version")
    head = bytes([data_id & 0xFF, data_id >> 8])
    d = None
    if request:
        fv, d = reconstruct(data[3], fv_of(gate_time_us))
        head += bytes([fv & 0xFF, fv >> 8])
    if crc8_j1850(head + data[1:]) != data[0]:
        raise Rejected("bad CRC")
    whole = int.from_bytes(bytes(data) + bytes(8 - len(data)), "little")
    out = [name, "counter=%d" % (data[1] & 0x0F)]
    if request:
        out.append("freshness=%d" % fv)
    for fname, byte, bit, bits, signed, enum in fields:
        raw = (whole >> (byte * 8 + bit)) & ((1 << bits) - 1)
        if signed and raw & (1 << (bits - 1)):
            raw -= 1 << bits
        if enum is not None and raw not in enum:
            raise Rejected("field out of range")
        out.append("%s=%d" % (fname, raw))
    return msg, " ".join(out), d


class GateReceiver:
    """The receiver rules of docs/protocol.md ("Alive counter", "Freshness"), gate side."""

    def __init__(self):
        self.last = {}  # ID -> (last counter, last accepted time us, stale run) or FV tick

    def accept(self, can_id, data, gate_time_us):
        try:
            msg, _, d = check(can_id, data, gate_time_us, O2G)
        except Rejected as e:
            return str(e)
        _, _, _, _, _, request, max_delta, _ = msg
        if request:
            if d < -MAX_AGE or d > MAX_LEAD:
                return "stale"
            tick = (gate_time_us >> TICK_SHIFT) + d
            last = self.last.get(can_id)
            if last is not None and tick == last:
                return "repeated"
            if last is not None and tick < last:
                return "stale"
            self.last[can_id] = tick
            return "accepted"
        counter = data[1] & 0x0F
        track = self.last.get(can_id)
        if track is not None and gate_time_us - track[1] <= 1_000_000:
            last_counter, _, stale_run = track
            delta = (counter - last_counter) & 0x0F
            if delta == 0:
                return "repeated"
            if delta > max_delta:
                stale_run += 1
                if stale_run < 3:
                    self.last[can_id] = (last_counter, track[1], stale_run)
                    return "stale"
        self.last[can_id] = (counter, gate_time_us, 0)
        return "accepted"


def frame_of(text):
    can_id, hexdata = text.split("#")
    return int(can_id, 16), bytes.fromhex(hexdata)


def main(path):
    assert crc8_j1850(b"123456789") == 0x4B, "CRC-8 check value"
    passed = failed = 0
    gate_time = None
    rx = GateReceiver()
    kinds = set()

    def verdict(ok, what):
        nonlocal passed, failed
        if ok:
            passed += 1
        else:
            failed += 1
            print("MISMATCH", what)

    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            if line.startswith("@gate_time_us="):
                gate_time = int(line.split("=", 1)[1])
                continue
            if line.startswith("!"):
                kinds.add("!")
                frame, want = line[1:].split("  ")[:2]
                try:
                    check(*frame_of(frame), gate_time)
                    got = "accepted"
                except Rejected as e:
                    got = str(e)
                # A fresh receiver: counter-judged frames are accepted as the first of their
                # ID, request frames only inside the window.
                if got == "accepted":
                    got = GateReceiver().accept(*frame_of(frame), gate_time)
                verdict(got == want, "%s: doc decoder %r, vector %r" % (frame, got, want))
                continue
            if line.startswith("~"):
                kinds.add("~")
                head, want = line[1:].split("  ")
                t_us, frame = head.split(" ")
                got = rx.accept(*frame_of(frame), int(t_us))
                verdict(got == want, "%s at %s: doc receiver %r, vector %r" % (frame, t_us, got, want))
                continue
            kinds.add(" ")
            frame, expected = line.split("  ", 1)
            try:
                _, got, _ = check(*frame_of(frame), gate_time)
            except Rejected as e:
                got = "rejected: %s" % e
            verdict(got == expected, "%s\n  doc decoder: %s\n  C++:         %s" % (frame, got, expected))
    if kinds != {" ", "!", "~"}:
        failed += 1
        print("the vector file lacks a section (good, negative or sequence)")
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
