#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Every airdock program behaves alike on its command line (common/program/airdock/program.hpp):
# --help exits 0 with a usage on stdout, --version exits 0 printing "<name> <version>" with the one
# version all programs share (cmake/AirdockVersion.cmake), an unknown option exits 2.
# usage: programs_cli.sh <program>...
set -u
fails=0
version=""
for prog in "$@"; do
  name=$(basename "$prog")
  out=$("$prog" --help 2>/dev/null); rc=$?
  if [[ $rc -ne 0 ]] || ! grep -qi "usage" <<<"$out"; then
    echo "FAIL $name --help: exit $rc"; echo "$out" | head -3; fails=$((fails + 1))
  fi
  out=$("$prog" --version 2>/dev/null); rc=$?
  v=${out#"$name "}
  if [[ $rc -ne 0 || "$out" != "$name "* || -z "$v" ]]; then
    echo "FAIL $name --version: exit $rc, '$out'"; fails=$((fails + 1))
  elif [[ -n "$version" && "$v" != "$version"* ]]; then  # a program may add details after it
    echo "FAIL $name --version: '$v', the others '$version'"; fails=$((fails + 1))
  fi
  version=${version:-$v}
  "$prog" --no-such-option >/dev/null 2>&1; rc=$?
  if [[ $rc -ne 2 ]]; then echo "FAIL $name --no-such-option: exit $rc, want 2"; fails=$((fails + 1)); fi
  [[ $fails -eq 0 ]] && echo "ok   $name: --help 0, --version '$v', usage error 2"
done
echo "$# programs, $fails failures"
exit $((fails > 0))
