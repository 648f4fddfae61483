#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# runtime_closure.sh BINARY [PACKAGE...]: the Debian packages a program needs at run time, and
# their size: what installing it on the vehicle brings (docs/io.md, "Runtime dependencies").
# Method:
#   1. the shared libraries the loader resolves for BINARY (ldd), each mapped to the package that
#      ships it (dpkg -S of the path and of its symlink target, with and without /usr);
#   2. PACKAGE... are added to that set (to measure a program as another build linked it);
#   3. the closure: the set and everything it Depends / Pre-Depends on, recursively
#      (apt-cache depends --recurse --installed, no Recommends / Suggests), installed packages only;
#   4. the sizes: dpkg's Installed-Size of every package of the closure, summed (KiB -> MB).
# On this host the packages are amd64; the arm64 and armhf packages are built from the same
# sources with the same Depends, so the count is the same there and the size close to it.
# Prints "packages N  installed MB M" and, with CLOSURE_LIST=1, the packages with their size.
set -euo pipefail
bin="${1:?usage: runtime_closure.sh BINARY [PACKAGE...]}"
shift
[[ -x "$bin" ]] || { echo "runtime_closure.sh: $bin is not an executable" >&2; exit 2; }

# The package of a library path: as ldd prints it, through its symlinks (update-alternatives'
# libblas.so.3), each also with and without /usr (usrmerge).
owner() {
  local p q
  for p in "$1" "$(readlink -f "$1")"; do
    for q in "$p" "${p#/usr}" "/usr$p"; do
      dpkg -S "$q" 2>/dev/null && return 0
    done
  done
  return 1
}

mapfile -t libs < <(ldd "$bin" | awk '/=> \// { print $3 } /^\t\/.*ld-linux/ { print $1 }')
direct=("$@")
for l in "${libs[@]}"; do
  pkg=$(owner "$l" | head -1 | cut -d: -f1 || true)
  [[ -n "$pkg" ]] || { echo "runtime_closure.sh: no package ships $l" >&2; exit 1; }
  direct+=("$pkg")
done
mapfile -t direct < <(printf '%s\n' "${direct[@]}" | sort -u)
mapfile -t closure < <(apt-cache depends --recurse --installed --no-recommends --no-suggests \
  --no-conflicts --no-breaks --no-replaces --no-enhances "${direct[@]}" 2>/dev/null |
  grep -E '^[a-z0-9]' | sed 's/:.*//' | sort -u)
total=0
for p in "${closure[@]}"; do
  kib=$(dpkg-query -W -f='${Installed-Size}' "$p" 2>/dev/null || echo 0)
  total=$((total + ${kib:-0}))
  [[ "${CLOSURE_LIST:-0}" == 1 ]] && printf '%8d KiB  %s\n' "${kib:-0}" "$p"
done
printf 'direct %d  packages %d  installed MB %d\n' "${#direct[@]}" "${#closure[@]}" $(((total + 512) / 1024))
