#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# toolchains/sysroot.sh ARCH [DIR]: makes DIR (default build/sysroot-ARCH) a sysroot of Debian 12
# for ARCH (arm64 | armhf) holding the packages of toolchains/sysroot-packages.txt and their whole
# dependency closure, unpacked with dpkg-deb -x (nothing is installed, on the host or in DIR: no
# maintainer scripts run, the host's dpkg knows nothing of it).
# The closure is resolved by apt itself, run with its own state under the cache folder
# (APT::Architecture=ARCH, an empty dpkg status, Debian's archive keyring): the host's apt lists,
# architectures and packages are not touched, so the host's -dev packages cannot be broken by a
# foreign architecture's versions.
# Cache: the .debs under ${AIRDOCK_SYSROOT_CACHE:-$HOME/.cache/airdock/sysroot}/ARCH (shared by
# the clones of the tree); DIR/.stamp holds the hash of the package list and this script, then
# the unpacked packages' names and versions (what docs/results.md counts). A sysroot whose stamp matches is used as is (no network);
# a changed list or script rebuilds it once.
# After unpacking, absolute symlinks (libc6-dev's libm.so -> /lib/..., ld.so) are made relative
# so they resolve inside DIR, for the cross linker and for qemu-user's -L DIR alike.
# Prints DIR on stdout. Exit 0, or 1 with a message on stderr.
set -euo pipefail
ARCH="${1:-}"
case "$ARCH" in
  arm64 | armhf) ;;
  *) echo "usage: $0 arm64|armhf [DIR]" >&2; exit 1 ;;
esac
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
DIR="${2:-$ROOT/build/sysroot-$ARCH}"
LIST="$HERE/sysroot-packages.txt"
CACHE="${AIRDOCK_SYSROOT_CACHE:-$HOME/.cache/airdock/sysroot}/$ARCH"
MIRROR="${AIRDOCK_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
SECURITY="${AIRDOCK_DEBIAN_SECURITY:-http://deb.debian.org/debian-security}"
KEYRING=/usr/share/keyrings/debian-archive-keyring.gpg

log() { printf '[sysroot %s] %s\n' "$ARCH" "$*" >&2; }
die() { log "error: $*"; exit 1; }

# PKGS: resolved with their dependencies; ALONE: unpacked without them (`--no-deps` in the list).
mapfile -t PKGS < <(sed -e 's/#.*//' "$LIST" | awk 'NF == 1 { print $1 }')
mapfile -t ALONE < <(sed -e 's/#.*//' "$LIST" | awk 'NF == 2 && $2 == "--no-deps" { print $1 }')
((${#PKGS[@]})) || die "no packages in $LIST"
bad=$(sed -e 's/#.*//' "$LIST" | awk 'NF > 2 || (NF == 2 && $2 != "--no-deps")' | head -1)
[[ -z "$bad" ]] || die "$LIST: cannot read the line '$bad' (a package name, optionally --no-deps)"
key="$(cat "$LIST" "${BASH_SOURCE[0]}" | sha256sum | cut -c1-16)"
if [[ -f "$DIR/.stamp" ]] && [[ "$(head -1 "$DIR/.stamp")" == "$key" ]]; then
  echo "$DIR"
  exit 0
fi

command -v apt-get >/dev/null || die "apt-get not found: the sysroot is made from Debian 12's packages"
[[ -r "$KEYRING" ]] || die "no $KEYRING (Debian's debian-archive-keyring package)"

# apt with its own state: sources, lists, dpkg status and archives under $CACHE/apt.
A="$CACHE/apt"
mkdir -p "$A/lists/partial" "$A/archives/partial" "$A/etc/preferences.d" "$A/etc/apt.conf.d"
: >"$A/status"
cat >"$A/etc/sources.list" <<EOF
deb [arch=$ARCH signed-by=$KEYRING] $MIRROR bookworm main
deb [arch=$ARCH signed-by=$KEYRING] $MIRROR bookworm-updates main
deb [arch=$ARCH signed-by=$KEYRING] $SECURITY bookworm-security main
EOF
APT_OPTS=(-o "APT::Architecture=$ARCH" -o "APT::Architectures::=$ARCH"
  -o "Dir::Etc=$A/etc" -o "Dir::Etc::SourceList=$A/etc/sources.list" -o "Dir::Etc::SourceParts=-"
  -o "Dir::Etc::Parts=$A/etc/apt.conf.d" -o "Dir::Etc::PreferencesParts=$A/etc/preferences.d"
  -o "Dir::State=$A" -o "Dir::State::Lists=$A/lists" -o "Dir::State::status=$A/status"
  -o "Dir::Cache=$A" -o "Dir::Cache::Archives=$A/archives" -o "Debug::NoLocking=1"
  -o "APT::Install-Recommends=0" -o "APT::Install-Suggests=0" -o "APT::Sandbox::User=root"
  -o "Acquire::Languages=none" -o "Acquire::Retries=3")

t0=$SECONDS
log "resolving ${#PKGS[@]} packages and their dependencies (apt, own state in $A)"
apt-get "${APT_OPTS[@]}" -qq update >"$CACHE/apt-update.log" 2>&1 ||
  { cat "$CACHE/apt-update.log" >&2; die "apt-get update for $ARCH failed"; }
# The closure as apt would install it on an empty system; the packages' names and versions.
apt-get "${APT_OPTS[@]}" -y -qq --download-only install "${PKGS[@]}" >"$CACHE/apt-download.log" 2>&1 ||
  { cat "$CACHE/apt-download.log" >&2; die "apt-get could not download the closure for $ARCH"; }
# The resolved set is what --simulate would install on the empty system.
mapfile -t SET < <(apt-get "${APT_OPTS[@]}" -s -qq install "${PKGS[@]}" 2>/dev/null |
  sed -n 's/^Inst \([^ ]*\) (\([^ ]*\) .*/\1_\2/p' | sort)
((${#SET[@]})) || die "apt resolved no packages for $ARCH"
for p in "${ALONE[@]}"; do
  ver=$(apt-cache "${APT_OPTS[@]}" policy "$p" 2>/dev/null | sed -n 's/^ *Candidate: //p')
  [[ -n "$ver" && "$ver" != "(none)" ]] || die "no candidate version of $p for $ARCH"
  (cd "$A/archives" && apt-get "${APT_OPTS[@]}" -qq download "$p" >/dev/null 2>&1) ||
    die "apt-get download $p ($ARCH) failed"
  SET+=("${p}_${ver}")
done

tmp="$DIR.tmp"
rm -rf "$tmp"
mkdir -p "$tmp"
n=0
for pv in "${SET[@]}"; do
  name="${pv%%_*}"
  ver="${pv#*_}"
  # archives are named name_version_arch.deb with the epoch's ':' escaped as %3a
  deb=$(ls "$A/archives/${name}_${ver/:/%3a}_"*.deb 2>/dev/null | head -1 || true)
  [[ -n "$deb" ]] || die "no downloaded .deb for $name $ver"
  dpkg-deb -x "$deb" "$tmp"
  n=$((n + 1))
done
# Absolute symlinks point into the host; make each relative to its own folder inside the sysroot.
while IFS= read -r link; do
  target="$(readlink "$link")"
  [[ "$target" == /* ]] || continue
  rel="$(realpath -m --relative-to="$(dirname "$link")" "$tmp$target")"
  ln -sfn "$rel" "$link"
done < <(find "$tmp" -type l)
# What update-alternatives would do in libblas3's and liblapack3's postinst (OpenCV's core
# needs libblas.so.3 and liblapack.so.3 by these names).
for alt in blas lapack; do
  for so in "$tmp"/usr/lib/*/"$alt"/lib"$alt".so.3; do
    [[ -e "$so" ]] || continue
    [[ -e "$(dirname "$(dirname "$so")")/lib$alt.so.3" ]] ||
      ln -s "$alt/lib$alt.so.3" "$(dirname "$(dirname "$so")")/lib$alt.so.3"
  done
done
{
  echo "$key"
  printf '%s\n' "${SET[@]}"
} >"$tmp/.stamp"
rm -rf "$DIR"
mv "$tmp" "$DIR"
log "$n packages unpacked into $DIR ($(du -sm "$DIR" | cut -f1) MB) in $((SECONDS - t0)) s"
echo "$DIR"
