#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# vm_kernel.sh [CACHE_ROOT]: makes sure Debian's generic amd64 kernel (the flavour with SocketCAN
# modules; the cloud flavour has none) is unpacked in the cache, and prints the folder that holds
#   vmlinux            the uncompressed ELF (CONFIG_PVH=y boots it directly with -kernel, which
#                      saves the 3-4 s the xz bzImage spends decompressing under TCG)
#   modules/*.ko       can can-raw can-bcm can-gw can-dev vcan vxcan
#   version            the kernel release string
# The versioned package name is resolved at run time (it moves with security updates). When apt
# cannot be asked (offline), the newest kernel already in the cache is used.
# Exit: 0 and the folder on stdout; 1 with a message on stderr when no kernel can be had.
set -euo pipefail
CACHE_ROOT="${1:-${AIRDOCK_VM_CACHE:-$HOME/.cache/airdock/vm}}"
mkdir -p "$CACHE_ROOT"
MODS=(can can-raw can-bcm can-gw can-dev vcan vxcan)

log() { printf '[vm_kernel] %s\n' "$*" >&2; }

resolve_pkg() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -1
}

complete() { [[ -s "$1/vmlinux" && -s "$1/version" && -s "$1/modules/vcan.ko" ]]; }

pkg="$(resolve_pkg || true)"
if [[ -z "$pkg" ]] && command -v apt-get >/dev/null && [[ $(id -u) -eq 0 ]]; then
  log "apt-cache knows no linux-image-amd64; running apt-get update once"
  apt-get update -qq >/dev/null 2>&1 || true
  pkg="$(resolve_pkg || true)"
fi

if [[ -z "$pkg" ]]; then
  newest="$(ls -1d "$CACHE_ROOT"/linux-image-* 2>/dev/null | sort -V | tail -1 || true)"
  if [[ -n "$newest" ]] && complete "$newest"; then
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
    newest="$(ls -1d "$CACHE_ROOT"/linux-image-* 2>/dev/null | sort -V | tail -1 || true)"
    if [[ -n "$newest" ]] && complete "$newest"; then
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
for m in "${MODS[@]}"; do
  f="$(find "$tmp/root/lib/modules/$kver" -name "$m.ko*" | head -1)"
  [[ -n "$f" ]] || { log "module $m missing from $pkg"; exit 1; }
  case "$f" in
    *.ko) cp "$f" "$tmp/out/modules/$m.ko" ;;
    *.ko.xz) xz -dc "$f" >"$tmp/out/modules/$m.ko" ;;
    *.ko.zst) zstd -dcq "$f" >"$tmp/out/modules/$m.ko" ;;
    *) log "unknown module compression: $f"; exit 1 ;;
  esac
done
echo "$kver" >"$tmp/out/version"
rm -rf "$dir"
mv "$tmp/out" "$dir"
log "cached $pkg: $(du -sh "$dir" | cut -f1)"
echo "$dir"
