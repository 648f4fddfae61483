#!/bin/sh
# SPDX-License-Identifier: MIT
# emulator_cli_test.sh EMULATOR: the process interface of dock_gate_emulator without a peer:
# stepped time (stdin "step"), the READY/EVENT/AT lines, a force script error, a bad bus spec.
EMU="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
printf 'step 600000\n' >"$tmp/in"
printf 'quit\n' >>"$tmp/in"
"$EMU" --stepped --bus udp:0:9 <"$tmp/in" >"$tmp/out" 2>&1 || { echo "FAIL stepped run exit $?"; fail=1; }
grep -q '^READY udp:127.0.0.1:[0-9]*->9$' "$tmp/out" || { echo "FAIL no READY line"; fail=1; }
grep -q '^EVENT GateEvent counter=0 event=7' "$tmp/out" || { echo "FAIL no Boot event"; fail=1; }
grep -q '^AT 600000$' "$tmp/out" || { echo "FAIL simulated time did not reach 600000 us"; fail=1; }
printf '0 0\nnot a sample\n' >"$tmp/script.txt"
"$EMU" --bus udp:0:9 --force-script "$tmp/script.txt" </dev/null >"$tmp/out2" 2>&1
[ $? -eq 2 ] && grep -q 'line 2' "$tmp/out2" || { echo "FAIL bad script not refused with its line"; cat "$tmp/out2"; fail=1; }
"$EMU" --bus tcp:1 </dev/null >"$tmp/out3" 2>&1
[ $? -eq 1 ] && grep -q 'bad transport spec' "$tmp/out3" || { echo "FAIL bad bus not refused"; cat "$tmp/out3"; fail=1; }
[ $fail -eq 0 ] && echo "emulator process interface ok"
exit $fail
