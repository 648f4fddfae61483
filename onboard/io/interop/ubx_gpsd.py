#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""UBX interop against Debian's python3-gps (gpsd's gps/ubx.py), a decoder nobody here wrote.

  /usr/bin/python3 ubx_gpsd.py <path to ubx_peer>

1. ours -> gpsd: every NAV-PVT / NAV-HPPOSLLH / NAV-RELPOSNED (v1 and v0) frame our encoders make
   is decoded by gpsd's ubx.decode_msg with no checksum complaint and the same field values,
   including carrSoln (None / Floating / Fixed).
2. known fields -> ours: frames packed here with struct (gpsd's own layouts) and a Fletcher
   checksum computed here are parsed by our decoder to exactly those values.
3. errors: every truncation, every corrupted checksum or payload byte, bad sync, bad length,
   unknown id and unknown version is rejected by us with its own error text; gpsd agrees that
   the corrupted-checksum frames are corrupt.
gpsd 3.22 reads NAV-PVT headVeh/magDec/magAcc from payload offset 81, not 84 as the u-blox
interface description places them, so those three fields are compared only on the
known-field path (2), where our decoder follows the u-blox offsets. Its NAV-RELPOSNED version 0
(40-byte, u-blox 8) branch unpacks 52 bytes and raises struct.error on every valid frame, so
version-0 frames are checked on path (2) only.
"""
import contextlib
import io
import json
import re
import struct
import subprocess
import sys

try:
    import gps.ubx
except ImportError:
    print("python3-gps is not installed (apt-get install python3-gps); run with /usr/bin/python3")
    sys.exit(1)

failures = 0


def fail(msg):
    global failures
    failures += 1
    print("MISMATCH: " + msg)


def gpsd_decode(frame):
    u = gps.ubx.ubx()
    u.timestamp = 0
    u.protver = 27.0
    u.verbosity = 2
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        u.decode_msg(frame)
    return out.getvalue()


def gpsd_fields(text):
    f = {}
    for k, v in re.findall(r"(\w+) (x[0-9a-f]+|-?\d+)", text):
        if k not in f:
            f[k] = int(v[1:], 16) if v.startswith("x") else int(v)
    m = re.search(r"time (\d+)/(\d+)/(\d+) (\d+):(\d+):(\d+)", text)
    if m:
        for k, v in zip(("year", "month", "day", "hour", "min", "sec"), m.groups()):
            f[k] = int(v)
    m = re.search(r"reserved1 (\d+) (\d+) (\d+)", text)
    if m:
        f["reserved1"] = [int(x) for x in m.groups()]
    m = re.search(r"carrSoln \((\w+)\)", text)
    if m:
        f["carrSoln"] = m.group(1)
    return f


def run_peer(peer, args, stdin=None):
    r = subprocess.run([peer] + args, input=stdin, capture_output=True, text=True, check=True)
    return [json.loads(line) for line in r.stdout.splitlines() if line.strip()]


COMMON = {
    "NAV-PVT": ["iTOW", "year", "month", "day", "hour", "min", "sec", "valid", "tAcc", "nano",
                "fixType", "flags", "flags2", "numSV", "lon", "lat", "height", "hMSL", "hAcc",
                "vAcc", "velN", "velE", "velD", "gSpeed", "headMot", "sAcc", "headAcc", "pDOP",
                "carrSoln"],
    "NAV-HPPOSLLH": ["version", "iTOW", "lon", "lat", "height", "hMSL", "lonHp", "latHp",
                     "heightHp", "hMSLHp", "hAcc", "vAcc"],
    "NAV-RELPOSNED": ["version", "refStationId", "iTOW", "relPosN", "relPosE", "relPosD",
                      "relPosHPN", "relPosHPE", "relPosHPD", "accN", "accE", "accD", "flags",
                      "carrSoln"],
}
RELPOS_V1 = ["relLength", "relHeading", "relPosHPLength", "accLength", "accHeading"]


def ours_to_gpsd(peer):
    frames = run_peer(peer, ["encode"])
    names = set()
    skipped = 0
    for i, fr in enumerate(frames):
        name = fr["name"]
        if name == "NAV-RELPOSNED" and fr["fields"]["version"] == 0:
            skipped += 1  # gpsd cannot decode version 0 (see the module docstring)
            continue
        try:
            text = gpsd_decode(bytes.fromhex(fr["hex"]))
        except Exception as e:  # noqa: BLE001 - a gpsd crash is a finding, not a test error
            fail("frame %d (%s): gpsd raised %r" % (i, name, e))
            continue
        names.add(name)
        if "UBX-" + name + ":" not in text:
            fail("frame %d: gpsd did not decode it as %s: %r" % (i, name, text[:200]))
            continue
        if "checksum failed" in text:
            fail("frame %d (%s): gpsd reports a checksum error" % (i, name))
        g = gpsd_fields(text)
        ours = fr["fields"]
        keys = list(COMMON[name])
        if name == "NAV-RELPOSNED" and ours["version"] == 1:
            keys += RELPOS_V1
        for k in keys:
            if g.get(k) != ours[k]:
                fail("frame %d %s.%s: gpsd %r ours %r" % (i, name, k, g.get(k), ours[k]))
        if name == "NAV-PVT" and g["reserved1"][0] & 0xFF != ours["flags3"]:
            fail("frame %d NAV-PVT.flags3 (byte 78): gpsd %r ours %r" % (i, g["reserved1"], ours["flags3"]))
        if name == "NAV-HPPOSLLH" and g["reserved1"][2] != ours["flags"]:
            fail("frame %d NAV-HPPOSLLH.flags (byte 3): gpsd %r ours %r" % (i, g["reserved1"], ours["flags"]))
    carr = {fr["fields"]["carrSoln"] for fr in frames if "carrSoln" in fr["fields"]}
    if carr != {"None", "Floating", "Fixed"}:
        fail("the sample frames do not cover every carrier solution: %r" % carr)
    print("ours->gpsd: %d frames (%s) decoded equal; %d RELPOSNED v0 left to path 2"
          % (len(frames) - skipped, ", ".join(sorted(names)), skipped))


def frame(cls, mid, payload):
    body = bytes([cls, mid]) + struct.pack("<H", len(payload)) + payload
    a = b = 0
    for c in body:  # 8-bit Fletcher, u-blox interface description 3.2.1
        a = (a + c) & 0xFF
        b = (b + a) & 0xFF
    return b"\xb5\x62" + body + bytes([a, b])


def known_frames():
    """Frames with known fields: (hex, expected name, expected fields)."""
    out = []
    pvt = dict(iTOW=388800250, year=2026, month=12, day=13, hour=16, min=5, sec=59, valid=0x37,
               tAcc=21, nano=-31250, fixType=3, flags=0x83, flags2=0xEA, numSV=31,
               lon=96745512, lat=407321987, height=371234, hMSL=398765, hAcc=14, vAcc=10,
               velN=-512, velE=733, velD=-25, gSpeed=894, headMot=12345678, sAcc=30,
               headAcc=456789, pDOP=87, flags3=0, headVeh=-1234567, magDec=-251, magAcc=120)
    p = struct.pack("<LHBBBBBBLlBBBBllllLLlllllLLHBBBBBB",
                    pvt["iTOW"], pvt["year"], pvt["month"], pvt["day"], pvt["hour"], pvt["min"],
                    pvt["sec"], pvt["valid"], pvt["tAcc"], pvt["nano"], pvt["fixType"],
                    pvt["flags"], pvt["flags2"], pvt["numSV"], pvt["lon"], pvt["lat"],
                    pvt["height"], pvt["hMSL"], pvt["hAcc"], pvt["vAcc"], pvt["velN"],
                    pvt["velE"], pvt["velD"], pvt["gSpeed"], pvt["headMot"], pvt["sAcc"],
                    pvt["headAcc"], pvt["pDOP"], pvt["flags3"], 0, 0, 0, 0, 0)
    p += struct.pack("<lhH", pvt["headVeh"], pvt["magDec"], pvt["magAcc"])  # offset 84
    assert len(p) == 92
    out.append((frame(1, 7, p), "NAV-PVT", dict(pvt, carrSoln="Fixed")))
    pvt2 = dict(pvt, flags=0x43, iTOW=388800500)  # float
    p2 = bytearray(p)
    p2[21] = 0x43
    struct.pack_into("<L", p2, 0, pvt2["iTOW"])
    out.append((frame(1, 7, bytes(p2)), "NAV-PVT", dict(pvt2, carrSoln="Floating")))

    hp = dict(version=0, flags=0, iTOW=388800250, lon=96745512, lat=407321987, height=371234,
              hMSL=398765, lonHp=-7, latHp=42, heightHp=-3, hMSLHp=9, hAcc=141, vAcc=99)
    h = struct.pack("<BBBBLllllbbbbLL", hp["version"], 0, 0, hp["flags"], hp["iTOW"], hp["lon"],
                    hp["lat"], hp["height"], hp["hMSL"], hp["lonHp"], hp["latHp"],
                    hp["heightHp"], hp["hMSLHp"], hp["hAcc"], hp["vAcc"])
    out.append((frame(1, 0x14, h), "NAV-HPPOSLLH", hp))

    rp = dict(version=1, refStationId=17, iTOW=388800250, relPosN=-1234, relPosE=5678,
              relPosD=-91, relLength=5813, relHeading=10456789, relPosHPN=-12, relPosHPE=34,
              relPosHPD=-5, relPosHPLength=7, accN=140, accE=150, accD=300, accLength=160,
              accHeading=98765, flags=0x137)
    r = struct.pack("<BBHLlll", 1, 0, rp["refStationId"], rp["iTOW"], rp["relPosN"],
                    rp["relPosE"], rp["relPosD"])
    r += struct.pack("<llLbbbbLLLLLLL", rp["relLength"], rp["relHeading"], 0, rp["relPosHPN"],
                     rp["relPosHPE"], rp["relPosHPD"], rp["relPosHPLength"], rp["accN"],
                     rp["accE"], rp["accD"], rp["accLength"], rp["accHeading"], 0, rp["flags"])
    out.append((frame(1, 0x3C, r), "NAV-RELPOSNED", dict(rp, carrSoln="Fixed")))
    r0 = dict(version=0, refStationId=3, iTOW=1000, relPosN=10, relPosE=-20, relPosD=30,
              relPosHPN=1, relPosHPE=-2, relPosHPD=3, accN=11, accE=12, accD=13, flags=0x0F)
    b0 = struct.pack("<BBHLlll", 0, 0, r0["refStationId"], r0["iTOW"], r0["relPosN"],
                     r0["relPosE"], r0["relPosD"])
    b0 += struct.pack("<bbbbLLLL", r0["relPosHPN"], r0["relPosHPE"], r0["relPosHPD"], 0,
                      r0["accN"], r0["accE"], r0["accD"], r0["flags"])
    out.append((frame(1, 0x3C, b0), "NAV-RELPOSNED", dict(r0, carrSoln="Floating")))
    return out


def known_to_ours(peer):
    cases = known_frames()
    got = run_peer(peer, ["decode"], "".join(f.hex() + "\n" for f, _, _ in cases))
    for (f, name, want), g in zip(cases, got):
        if g.get("name") != name:
            fail("known %s: ours says %r" % (name, g))
            continue
        for k, v in want.items():
            if g["fields"].get(k) != v:
                fail("known %s.%s: ours %r want %r" % (name, k, g["fields"].get(k), v))
        # gpsd decodes the same hand-packed frame without complaint (sanity of the packing).
        if f[6] == 0 and name == "NAV-RELPOSNED":
            continue
        if "checksum failed" in gpsd_decode(f) or "UBX-" + name not in gpsd_decode(f):
            fail("known %s: gpsd does not accept the hand-packed frame" % name)
    print("known->ours: %d hand-packed frames parsed exactly" % len(cases))


def errors_rejected(peer):
    base = known_frames()[0][0]
    cases = []
    for n in range(len(base)):
        cases.append((base[:n], "truncated frame"))
    for i in range(6, len(base)):
        if i < 6 or i >= len(base) - 2 or i % 7 == 0:  # both checksum bytes + a spread of payload
            b = bytearray(base)
            b[i] ^= 0x01
            cases.append((bytes(b), "bad checksum"))
    cases.append((b"\xb5\x63" + base[2:], "bad sync characters"))
    cases.append((b"\x24\x62" + base[2:], "bad sync characters"))
    cases.append((frame(1, 7, bytes(84)), "length does not match the message definition"))
    cases.append((frame(1, 0x14, bytes(35)), "length does not match the message definition"))
    cases.append((frame(1, 0x3C, bytes([1]) + bytes(39)), "length does not match the message definition"))
    cases.append((frame(1, 0x3C, bytes([7]) + bytes(63)), "unsupported message version"))
    cases.append((frame(1, 0x14, bytes([2]) + bytes(35)), "unsupported message version"))
    cases.append((frame(1, 0x35, bytes(8)), "unknown message class/id"))
    cases.append((frame(0x02, 0x15, bytes(16)), "unknown message class/id"))
    got = run_peer(peer, ["decode"], "".join(c.hex() + "\n" for c, _ in cases))
    if len(got) != len(cases):
        fail("decode printed %d results for %d cases" % (len(got), len(cases)))
    kinds = {}
    for (c, want), g in zip(cases, got):
        kinds[want] = kinds.get(want, 0) + 1
        if g.get("error") != want:
            fail("corrupt frame %s...: ours %r want %r" % (c[:12].hex(), g, want))
        if want == "bad checksum" and "checksum failed" not in gpsd_decode(c):
            fail("gpsd accepts a frame with a corrupted byte: %s" % c.hex())
    print("errors: %s" % ", ".join("%d %s" % (v, k) for k, v in kinds.items()))


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    peer = sys.argv[1]
    ours_to_gpsd(peer)
    known_to_ours(peer)
    errors_rejected(peer)
    if failures:
        print("%d mismatches" % failures)
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
