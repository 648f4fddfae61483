#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# dock_gate_cli_test.sh DOCK_GATE EMULATOR: the dock_gate CLI against dock_gate_emulator over UDP
# on 127.0.0.1 (ports picked from the shell's PID so parallel ctest runs do not collide):
# status, get/set, arm with the hash, close, release refused without confirmation and accepted
# with it, counters after an injected bad frame, monitor words, --version, usage errors (exit 2).
set -u
DG="$1" EMU="$2"
BASE=$((40000 + ($$ % 5000) * 2))
tmp="$(mktemp -d)"
mkfifo "$tmp/in"
"$EMU" --bus "udp:$BASE" <"$tmp/in" >"$tmp/emu.log" 2>&1 &
emu=$!
exec 3>"$tmp/in"  # keeps the emulator's stdin open
trap 'kill $emu 2>/dev/null; wait $emu 2>/dev/null; rm -rf "$tmp"' EXIT
fail=0
check() { # description command...
  local what="$1"; shift
  if "$@" >"$tmp/out" 2>&1; then echo "ok   $what"; else echo "FAIL $what"; cat "$tmp/out"; fail=1; fi
}
expect_out() { # description pattern command...
  local what="$1" pat="$2"; shift 2
  "$@" >"$tmp/out" 2>&1
  if grep -q -- "$pat" "$tmp/out"; then echo "ok   $what"; else echo "FAIL $what (want /$pat/)"; cat "$tmp/out"; fail=1; fi
}
dg() { "$DG" --bus "udp:$BASE" --timeout 2 "$@"; }
sleep 0.5
expect_out "status shows OPEN and the hash" 'state=OPEN.*' dg status
grep -q 'config_hash=' "$tmp/out" && grep -q 'firmware=' "$tmp/out" || { echo "FAIL status lacks the info pages"; cat "$tmp/out"; fail=1; }
expect_out "get all parameters"             'debounce_samples *2'     dg get all
check      "set a parameter"                                          dg set contact_threshold_mN 4000
expect_out "the set value reads back"       'contact_threshold_mN 4000' dg get 0
expect_out "out of range refused locally"   'out of the parameter'    dg set contact_threshold_mN 1
expect_out "arm quotes the current hash"    'arm: accepted'           dg arm
expect_out "set refused while ARMED"        'rejected'                dg set debounce_samples 3
check      "disarm"                                                   dg disarm
check      "close"                                                    dg close
sleep 0.3
expect_out "release needs typed RELEASE"    'not confirmed'           sh -c "echo no | $DG --bus udp:$BASE --timeout 2 release"
expect_out "release confirmed"              'release: accepted'       sh -c "echo RELEASE | $DG --bus udp:$BASE --timeout 2 release"
check      "inject a bad-CRC heartbeat"                               dg inject 0D0#0021030000000000
sleep 0.3
expect_out "gate counted the bad CRC"       'rx_bad_crc=[1-9]'        dg counters
expect_out "listen-only refuses commands"   'listen-only allows'      dg --listen-only arm
expect_out "monitor decodes frames"         'GateStatus counter='     dg monitor --seconds 0.3
grep -q 'GateStatus counter=.* \[OPEN\]' "$tmp/out" || { echo "FAIL monitor prints the state as a word"; cat "$tmp/out"; fail=1; }
expect_out "--version names the protocol"   'gatecan protocol 2.1'    "$DG" --version
for args in "" "frobnicate" "get" "set contact_threshold_mN" "calibrate" "--timeout x status" "--nonsense status"; do
  # shellcheck disable=SC2086
  "$DG" --bus "udp:$BASE" $args >"$tmp/out" 2>&1
  rc=$?
  if [ "$rc" -eq 2 ]; then echo "ok   usage error exits 2: '$args'"; else echo "FAIL usage error '$args' exits $rc, not 2"; cat "$tmp/out"; fail=1; fi
done
"$DG" --help >"$tmp/out" 2>&1 && echo "ok   --help exits 0" || { echo "FAIL --help"; fail=1; }
if ! kill -0 $emu 2>/dev/null; then echo "FAIL the emulator died"; cat "$tmp/emu.log"; fail=1; fi
exit $fail
