#!/bin/sh
# SPDX-License-Identifier: MIT
# The test batch run inside the VM as /run.sh (one boot for every `vm` test). Each case prints
# "AIRDOCK_CASE <name> PASS|FAIL"; GoogleTest programs print their own "[       OK ] <name>"
# lines, which vm_case.sh reads the same way (a case without its line failed or never ran).
# Exit status: 0 when the batch ran to its end (the cases carry their own results); the batch's
# overall verdict is printed as "AIRDOCK_VM_BATCH ok|failed".
rc=0
case_result() { # name status
  if [ "$2" = 0 ]; then echo "AIRDOCK_CASE $1 PASS"; else echo "AIRDOCK_CASE $1 FAIL"; rc=1; fi
}

# Kernel CAN stack smoke: a frame sent by cansend on vcan0 is seen by candump.
candump -L -n 1 vcan0 >/tmp/smoke.log 2>&1 &
dump=$!
sleep 0.3
cansend vcan0 123#DEADBEEF
wait $dump
grep -q 'vcan0 123#DEADBEEF' /tmp/smoke.log
case_result VmSmoke.CansendCandump $?

# dock_gate (the CLI) against dock_gate_emulator on vcan0.
if [ -x /bin/dock_gate ] && [ -x /bin/dock_gate_emulator ]; then
  mkfifo /tmp/emu.in
  dock_gate_emulator --bus can:vcan0 </tmp/emu.in >/tmp/emu.log 2>&1 &
  emu=$!
  exec 3>/tmp/emu.in  # the emulator's stdin stays open
  sleep 0.5
  dock_gate --bus can:vcan0 --timeout 3 status >/tmp/dg.log 2>&1
  cat /tmp/dg.log
  grep -q 'state=OPEN' /tmp/dg.log && grep -q 'config_hash=' /tmp/dg.log
  case_result VmCli.DockGateStatusOverVcan $?
  # Only one gate may be on vcan0 when the next cases start their own.
  kill "$emu"
  wait "$emu" 2>/dev/null
  exec 3>&-
  if pidof dock_gate_emulator >/dev/null; then echo "AIRDOCK_VM a dock_gate_emulator is still running"; rc=1; fi
fi

# The GoogleTest programs built for the VM (each gets vcan0 and the other binaries in /bin).
for t in /bin/*_vm_tests; do
  [ -x "$t" ] || continue
  echo "AIRDOCK_VM running $t"
  "$t" --gtest_color=no || rc=1
done
if [ "$rc" = 0 ]; then echo "AIRDOCK_VM_BATCH ok"; else echo "AIRDOCK_VM_BATCH failed"; fi
exit 0
