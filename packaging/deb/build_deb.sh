#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the airdock .deb from a configured and built tree (./dock package calls this).
#   packaging/deb/build_deb.sh <amd64|arm64|armhf> <build dir> <output dir>
# Contents: /usr/bin/{dock_onboard,dock_replay,dock_calibrate,dock_gate}, the systemd unit
# /lib/systemd/system/airdock.service, /etc/airdock/onboard.yaml (conffile), the docs the
# vehicle needs under /usr/share/doc/airdock. Depends: dpkg-shlibdeps on the programs for the
# build machine's architecture (amd64 here); for a cross build the shared libraries the programs
# need (objdump -p NEEDED) mapped to the Debian packages that ship them on the host (dpkg -S),
# without version constraints (the sysroot's packages are not in this machine's dpkg database).
# Prints the path of the .deb on its last line.
set -euo pipefail
ARCH=$1 BUILD=$2 OUT=$3
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
die() { echo "build_deb: $*" >&2; exit 1; }
case "$ARCH" in amd64 | arm64 | armhf) ;; *) die "unknown architecture '$ARCH' (amd64 | arm64 | armhf)" ;; esac
[[ -f "$BUILD/CMakeCache.txt" ]] || die "$BUILD is not a configured build tree"
VERSION=$(cat "$BUILD/airdock-version.txt" 2>/dev/null) || die "$BUILD/airdock-version.txt missing (configure again)"

declare -A WHERE=([dock_onboard]=onboard/app [dock_replay]=onboard/app
  [dock_calibrate]=onboard/perception [dock_gate]=onboard/gatelink)
PROGRAMS=(dock_onboard dock_replay dock_calibrate dock_gate)
STAGE=$(mktemp -d)
trap 'rm -rf "$STAGE"' EXIT
PKG="$STAGE/airdock"
mkdir -p "$PKG/DEBIAN" "$PKG/usr/bin" "$PKG/lib/systemd/system" "$PKG/etc/airdock" \
  "$PKG/usr/share/doc/airdock"
for p in "${PROGRAMS[@]}"; do
  bin="$BUILD/${WHERE[$p]}/$p"
  [[ -x "$bin" ]] || die "$bin was not built (cmake --build $BUILD --target ${PROGRAMS[*]})"
  install -m 0755 "$bin" "$PKG/usr/bin/$p"
done
# The target architecture's strip (a cross build's programs are ARM ELF).
STRIP=strip
case "$ARCH" in
  arm64) STRIP=aarch64-linux-gnu-strip ;;
  armhf) STRIP=arm-linux-gnueabihf-strip ;;
esac
if command -v "$STRIP" >/dev/null; then "$STRIP" --strip-unneeded "$PKG"/usr/bin/*; fi
install -m 0644 "$HERE/airdock.service" "$PKG/lib/systemd/system/airdock.service"
install -m 0644 "$HERE/onboard.yaml" "$PKG/etc/airdock/onboard.yaml"
for d in config.md vehicle-setup.md package.md sil.md; do
  [[ -f "$ROOT/docs/$d" ]] && install -m 0644 "$ROOT/docs/$d" "$PKG/usr/share/doc/airdock/$d"
done
printf 'airdock: MIT licence (SPDX-License-Identifier: MIT), https://github.com/airdock\n' \
  >"$PKG/usr/share/doc/airdock/copyright"
for s in postinst prerm postrm; do install -m 0755 "$HERE/$s" "$PKG/DEBIAN/$s"; done
echo /etc/airdock/onboard.yaml >"$PKG/DEBIAN/conffiles"

# Depends.
if [[ "$ARCH" == "$(dpkg --print-architecture)" ]]; then
  command -v dpkg-shlibdeps >/dev/null || die "dpkg-shlibdeps missing (apt-get install dpkg-dev)"
  mkdir -p "$STAGE/src/debian"
  printf 'Source: airdock\n\nPackage: airdock\nArchitecture: %s\n' "$ARCH" >"$STAGE/src/debian/control"
  DEPENDS=$(cd "$STAGE/src" && dpkg-shlibdeps -O "$PKG"/usr/bin/* 2>/dev/null |
    sed -n 's/^shlibs:Depends=//p')
else
  # objdump of the build machine reads any ELF's dynamic section.
  libs=$(for f in "$PKG"/usr/bin/*; do objdump -p "$f" | awk '/NEEDED/ {print $2}'; done | sort -u)
  pkgs=()
  for l in $libs; do
    p=$(dpkg -S "*/$l" 2>/dev/null | head -1 | cut -d: -f1) || true
    [[ -n "$p" ]] && pkgs+=("$p") || echo "build_deb: warning: no host package ships $l" >&2
  done
  DEPENDS=$(printf '%s\n' "${pkgs[@]}" | sort -u | paste -sd, | sed 's/,/, /g')
fi
[[ -n "$DEPENDS" ]] || die "no Depends computed"
SIZE=$(du -sk "$PKG" | cut -f1)
cat >"$PKG/DEBIAN/control" <<EOC
Package: airdock
Version: $VERSION
Architecture: $ARCH
Maintainer: airdock developers <airdock@localhost>
Installed-Size: $SIZE
Depends: $DEPENDS, passwd
Section: misc
Priority: optional
Homepage: https://github.com/airdock
Description: in-flight docking of a multirotor with a moving platform (onboard stack)
 dock_onboard, the flight program of the companion computer (MAVLink offboard or guided
 attitude setpoints from the docking planner, RTK GNSS, AprilTag camera, gate on CAN), as a
 systemd service (airdock.service, config /etc/airdock/onboard.yaml, logs /var/log/airdock);
 dock_replay, dock_calibrate and dock_gate for the field.
EOC
mkdir -p "$OUT"
DEB="$OUT/airdock_${VERSION}_${ARCH}.deb"
dpkg-deb --root-owner-group --build "$PKG" "$DEB" >/dev/null
echo "$DEB"
