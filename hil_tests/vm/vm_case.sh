#!/bin/sh
# SPDX-License-Identifier: MIT
# vm_case.sh CONSOLE_LOG CASE: the result of one `vm` case from the console of the batch boot.
# Exit 0 when the case passed, 77 (ctest SKIP) when the VM was skipped because qemu cannot start,
# 1 when it failed or never ran (its output is printed).
log="$1" name="$2"
if [ ! -f "$log" ]; then echo "no console log $log: the vm_boot fixture did not run"; exit 1; fi
if grep -a -q 'AIRDOCK_VM_SKIP' "$log"; then
  grep -a 'AIRDOCK_VM_SKIP' "$log"; exit 77
fi
if grep -a -q -e "AIRDOCK_CASE $name PASS" -e "^\[       OK \] $name " "$log"; then
  echo "$name passed in the VM"; exit 0
fi
echo "$name did not pass in the VM; console excerpt:"
tr -d '\r' <"$log" | grep -a -A40 -e "\[ RUN      \] $name\$" -e "AIRDOCK_CASE $name" | head -60
exit 1
