#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# vm_run.sh: boots Debian's generic kernel under qemu-system-x86_64 (TCG, no KVM needed) with a
# busybox initramfs around our test programs, runs a script inside with vcan0 up, and reports.
#
#   vm_run.sh --out DIR --script FILE [--bin FILE]... [--file SRC=DST]... [--timeout S]
#             [--mem MB] [--video] [--compress gzip|none] [-- ARGS for the script]
#
#   --bin FILE     copied to /bin/<name> with every library `ldd` lists (dynamic binaries work,
#                  including ASan builds); can-utils' cansend/candump go in the same way
#   --file S=D     any other file, copied to D inside the VM
#   --script FILE  becomes /run.sh; its exit status is the VM's result
#   --video        also copies the vivid V4L2 modules to /lib/modules/video/ with their load
#                  order (video/order); the script loads them (vm_init.sh does not)
#   --compress     the initramfs: gzip -1 (default), or none for a large one (OpenCV's videoio
#                  pulls in ~270 MB of libraries: gunzip under TCG costs more than reading it
#                  uncompressed; see docs/results/io.md)
# Output: DIR/console.log (the serial console, CRLF as qemu gives it), DIR/initrd.cpio[.gz].
# Exit: the script's status read from the marker line; 77 (ctest SKIP) only when qemu cannot start
# at all (no binary, or it dies before the kernel prints anything); 124 on timeout; 1 otherwise.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
OUT="" SCRIPT="" TIMEOUT=90 MEM=512 VIDEO=0 COMPRESS=gzip
BINS=() FILES=() ARGS=()
while (($#)); do
  case "$1" in
    --out) OUT="$2"; shift 2 ;;
    --script) SCRIPT="$2"; shift 2 ;;
    --bin) BINS+=("$2"); shift 2 ;;
    --file) FILES+=("$2"); shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    --mem) MEM="$2"; shift 2 ;;
    --video) VIDEO=1; shift ;;
    --compress) COMPRESS="$2"; shift 2 ;;
    --) shift; ARGS=("$@"); break ;;
    *) echo "vm_run.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -n "$OUT" && -n "$SCRIPT" ]] || { echo "vm_run.sh: --out and --script are required" >&2; exit 2; }
[[ "$COMPRESS" == gzip || "$COMPRESS" == none ]] || { echo "vm_run.sh: --compress gzip|none" >&2; exit 2; }
log() { printf '[vm_run] %s\n' "$*" >&2; }
ms() { echo $(($(date +%s%N) / 1000000)); }
t0=$(ms)

QEMU="${AIRDOCK_QEMU:-qemu-system-x86_64}"
if ! command -v "$QEMU" >/dev/null || ! "$QEMU" -version >/dev/null 2>&1; then
  log "SKIP: qemu cannot start ($QEMU is missing or broken; install qemu-system-x86)"
  mkdir -p "$OUT" && echo "AIRDOCK_VM_SKIP qemu cannot start: $QEMU missing or broken" >"$OUT/console.log"
  exit 77
fi

KDIR="$("$HERE/vm_kernel.sh")"

mkdir -p "$OUT"
root="$OUT/initrd"
rm -rf "$root"
mkdir -p "$root"/{bin,sbin,proc,sys,dev,tmp,lib/modules,usr/bin}
cp "$(command -v busybox)" "$root/bin/busybox"
ln -s busybox "$root/bin/sh"
ldd "$root/bin/busybox" >/dev/null 2>&1 &&
  { log "busybox is not the static one (install busybox-static)"; exit 1; }
cp "$KDIR"/modules/*.ko "$root/lib/modules/"
if ((VIDEO)); then
  [[ -s "$KDIR/video/order" ]] ||
    { log "the kernel cache $KDIR has no video modules (vm_kernel.sh could not fetch them)"; exit 1; }
  mkdir -p "$root/lib/modules/video"
  cp "$KDIR"/video/*.ko "$KDIR/video/order" "$root/lib/modules/video/"
fi
cp "$HERE/vm_init.sh" "$root/init"
cp "$SCRIPT" "$root/run.sh"
chmod +x "$root/init" "$root/run.sh"

copy_libs() {
  local lib
  # "libfoo.so => /path (addr)" and "/lib64/ld-linux-x86-64.so.2 (addr)"
  for lib in $(ldd "$1" 2>/dev/null | grep -o '/[^ ]*' || true); do
    [[ -e "$root$lib" ]] && continue
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done
}
for b in "${BINS[@]}"; do
  [[ -x "$b" ]] || { log "not an executable: $b"; exit 1; }
  cp -L "$b" "$root/bin/$(basename "$b")"
  copy_libs "$b"
done
for f in "${FILES[@]}"; do
  src="${f%%=*}" dst="${f#*=}"
  mkdir -p "$root$(dirname "$dst")"
  cp -L "$src" "$root$dst"
done
rm -f "$OUT/initrd.cpio.gz" "$OUT/initrd.cpio"
if [[ "$COMPRESS" == gzip ]]; then
  initrd="$OUT/initrd.cpio.gz"
  (cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$initrd"
else
  initrd="$OUT/initrd.cpio"
  (cd "$root" && find . | cpio -o -H newc --quiet) >"$initrd"
fi
rm -rf "$root"  # the tree is in the archive (hundreds of MB with OpenCV)
t1=$(ms)

append="console=ttyS0 quiet panic=-1 cryptomgr.notests"
((${#ARGS[@]})) && append+=" -- ${ARGS[*]}"
set +e
# -no-reboot with panic=-1: a kernel panic ends qemu instead of hanging until the timeout.
timeout --kill-after=5 "$TIMEOUT" "$QEMU" -nodefaults -display none -serial stdio -no-reboot \
  -m "$MEM" -smp 1 -kernel "$KDIR/vmlinux" -initrd "$initrd" -append "$append" \
  </dev/null >"$OUT/console.log" 2>"$OUT/qemu.err"
qrc=$?
set -e
t2=$(ms)
log "initramfs $((t1 - t0)) ms, boot+run $((t2 - t1)) ms (kernel $(cat "$KDIR/version"))"

marker="$(grep -a -o 'AIRDOCK_VM_DONE rc=[0-9]*' "$OUT/console.log" | tail -1 || true)"
if [[ -n "$marker" ]]; then
  exit "${marker##*rc=}"
fi
if ((qrc == 124 || qrc == 137)); then
  log "FAIL: the VM did not finish within $TIMEOUT s (see $OUT/console.log)"
  exit 124
fi
if [[ ! -s "$OUT/console.log" ]]; then
  log "SKIP: qemu cannot start (exit $qrc): $(head -c 500 "$OUT/qemu.err")"
  echo "AIRDOCK_VM_SKIP qemu cannot start: $(head -1 "$OUT/qemu.err")" >>"$OUT/console.log"
  exit 77
fi
log "FAIL: no marker line (qemu exit $qrc); console tail:"
tail -c 2000 "$OUT/console.log" | tr -d '\r' >&2
exit 1
