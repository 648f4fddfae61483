#!/bin/sh
# SPDX-License-Identifier: MIT
# /init of the airdock test VM (busybox sh). Mounts the pseudo file systems, loads the CAN
# modules in dependency order, brings up vcan0, runs /run.sh (the test batch) and prints the
# marker line that vm_run.sh reads: "AIRDOCK_VM_DONE rc=<status>". Words after `--` on the kernel
# command line arrive here as "$@" and are passed to /run.sh.
/bin/busybox --install -s /bin
export PATH=/bin:/sbin:/usr/bin
export LD_LIBRARY_PATH=/lib/x86_64-linux-gnu:/usr/lib/x86_64-linux-gnu
export HOME=/tmp TMPDIR=/tmp
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
ok=1
for m in can can-raw can-bcm can-gw can-dev vcan vxcan; do
  insmod "/lib/modules/$m.ko" || { echo "AIRDOCK_VM insmod $m failed"; ok=0; }
done
ip link set up lo
ip link add dev vcan0 type vcan && ip link set up vcan0 || { echo "AIRDOCK_VM no vcan0"; ok=0; }
if [ "$ok" = 1 ]; then
  sh /run.sh "$@"
  rc=$?
else
  rc=125
fi
echo "AIRDOCK_VM_DONE rc=$rc"
sync
poweroff -f
