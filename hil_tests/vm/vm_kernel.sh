#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# vm_kernel.sh [CACHE_ROOT]: makes sure Debian's generic amd64 kernel (the flavour with SocketCAN
# modules; the cloud flavour has none) is unpacked in the cache, and prints the folder that holds
#   vmlinux            the uncompressed ELF (CONFIG_PVH=y boots it directly with -kernel, which
#                      saves the 3-4 s the xz bzImage spends decompressing under TCG)
#   modules/*.ko       can can-raw can-bcm can-gw can-dev vcan vxcan (loaded by vm_init.sh)
#   video/*.ko         the vivid virtual V4L2 driver and every module it needs, and
#   video/order        their names in load order (dependencies first), from each module's
#                      .modinfo "depends=" (what `modinfo -F depends` prints); loaded only by the
#                      camera VM's script (vm_camera.sh), never by the CAN boot
#   version            the kernel release string
# The versioned package name is resolved at run time (it moves with security updates). When apt
# cannot be asked (offline), the newest kernel already in the cache is used. A cache entry from
# before the video modules were extracted counts as incomplete and is fetched again once; offline,
# such an entry still serves the CAN tests (the camera VM then reports the missing video/order).
# Exit: 0 and the folder on stdout; 1 with a message on stderr when no kernel can be had.
set -euo pipefail
CACHE_ROOT="${1:-${AIRDOCK_VM_CACHE:-$HOME/.cache/airdock/vm}}"
mkdir -p "$CACHE_ROOT"
MODS=(can can-raw can-bcm can-gw can-dev vcan vxcan)
VIDEO_ROOTS=(vivid)  # their dependencies are found in the package

log() { printf '[vm_kernel] %s\n' "$*" >&2; }

resolve_pkg() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -1
}

can_ok() { [[ -s "$1/vmlinux" && -s "$1/version" && -s "$1/modules/vcan.ko" ]]; }
complete() { can_ok "$1" && [[ -s "$1/video/order" && -s "$1/video/vivid.ko" ]]; }
# Offline fallback: the newest cached kernel, complete if one is, else one the CAN tests can use.
newest_cached() {
  local d best=""
  for d in $(ls -1d "$CACHE_ROOT"/linux-image-* 2>/dev/null | sort -V); do
    if complete "$d"; then best="$d"; elif [[ -z "$best" ]] || ! complete "$best"; then
      can_ok "$d" && best="$d"
    fi
  done
  [[ -n "$best" ]] || return 1
  complete "$best" || log "the cached $(basename "$best") has no video modules (fetched again when apt works)"
  echo "$best"
}

pkg="$(resolve_pkg || true)"
if [[ -z "$pkg" ]] && command -v apt-get >/dev/null && [[ $(id -u) -eq 0 ]]; then
  log "apt-cache knows no linux-image-amd64; running apt-get update once"
  apt-get update -qq >/dev/null 2>&1 || true
  pkg="$(resolve_pkg || true)"
fi

if [[ -z "$pkg" ]]; then
  if newest="$(newest_cached)"; then
    log "apt cannot resolve linux-image-amd64; using the cached $(basename "$newest")"
    echo "$newest"
    exit 0
  fi
  log "cannot resolve linux-image-amd64 with apt-cache and nothing is cached in $CACHE_ROOT"
  exit 1
fi

dir="$CACHE_ROOT/$pkg"
if complete "$dir"; then
  echo "$dir"
  exit 0
fi

log "fetching $pkg into $dir (once)"
tmp="$(mktemp -d "$CACHE_ROOT/.fetch.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
if ! (cd "$tmp" && apt-get download "$pkg" >/dev/null 2>"$tmp/apt.err"); then
  # Stale package lists name a version the mirror no longer has: refresh once and re-resolve.
  if [[ $(id -u) -eq 0 ]]; then
    log "apt-get download $pkg failed; running apt-get update and retrying"
    apt-get update -qq >/dev/null 2>&1 || true
    pkg="$(resolve_pkg || true)"
    dir="$CACHE_ROOT/$pkg"
    if [[ -n "$pkg" ]] && complete "$dir"; then echo "$dir"; exit 0; fi
  fi
  if [[ -z "$pkg" ]] || ! (cd "$tmp" && apt-get download "$pkg" >/dev/null 2>"$tmp/apt.err"); then
    cat "$tmp/apt.err" >&2
    if newest="$(newest_cached)"; then
      log "apt-get download failed; using the cached $(basename "$newest")"
      echo "$newest"
      exit 0
    fi
    log "apt-get download ${pkg:-linux-image-amd64} failed"
    exit 1
  fi
fi
kver="${pkg#linux-image-}"
deb="$(ls "$tmp"/*.deb | head -1)"
dpkg-deb -x "$deb" "$tmp/root"
bz="$tmp/root/boot/vmlinuz-$kver"
[[ -s "$bz" ]] || { log "no boot/vmlinuz-$kver in $deb"; exit 1; }

mkdir -p "$tmp/out/modules"
# vmlinux: the bzImage carries the kernel ELF as one xz stream; find its magic (FD 37 7A 58 5A 00)
# and decompress that stream alone (what follows it is setup data, not xz).
/usr/bin/python3 - "$bz" "$tmp/out/vmlinux" <<'PY'
import lzma, sys
data = open(sys.argv[1], 'rb').read()
off = data.find(b'\xfd7zXZ\x00')
if off < 0:
    sys.exit('no xz stream in ' + sys.argv[1])
d = lzma.LZMADecompressor(format=lzma.FORMAT_XZ)
elf = d.decompress(data[off:])
if elf[:4] != b'\x7fELF':
    sys.exit('the xz stream in %s is not an ELF' % sys.argv[1])
open(sys.argv[2], 'wb').write(elf)
PY
# extract_module NAME DIR: the module's uncompressed .ko as DIR/NAME.ko (module names treat - and
# _ alike: the file may use either).
extract_module() {
  local m="$1" f
  f="$(find "$tmp/root/lib/modules/$kver" \( -name "$m.ko*" -o -name "${m//-/_}.ko*" \
       -o -name "${m//_/-}.ko*" \) | head -1)"
  [[ -n "$f" ]] || { log "module $m missing from $pkg"; return 1; }
  case "$f" in
    *.ko) cp "$f" "$2/$m.ko" ;;
    *.ko.xz) xz -dc "$f" >"$2/$m.ko" ;;
    *.ko.zst) zstd -dcq "$f" >"$2/$m.ko" ;;
    *) log "unknown module compression: $f"; return 1 ;;
  esac
}
for m in "${MODS[@]}"; do extract_module "$m" "$tmp/out/modules" || exit 1; done
# The video modules: depth-first over each module's "depends=" (its .modinfo section, what
# `modinfo -F depends` reads; objcopy because kmod is not installed on the build machines),
# appending a module after its dependencies, so video/order is a valid insmod order.
mkdir -p "$tmp/out/video"
declare -A seen=()
visit() {
  local m="$1" d
  [[ -n "${seen[$m]:-}" ]] && return 0
  seen[$m]=1
  extract_module "$m" "$tmp/out/video" || return 1
  objcopy -O binary --only-section=.modinfo "$tmp/out/video/$m.ko" "$tmp/modinfo"
  for d in $(tr '\0' '\n' <"$tmp/modinfo" | sed -n 's/^depends=//p' | tr ',' ' '); do
    visit "$d" || return 1
  done
  echo "$m" >>"$tmp/out/video/order"
}
for m in "${VIDEO_ROOTS[@]}"; do visit "$m" || exit 1; done
echo "$kver" >"$tmp/out/version"
rm -rf "$dir"
mv "$tmp/out" "$dir"
log "cached $pkg: $(du -sh "$dir" | cut -f1)"
echo "$dir"
