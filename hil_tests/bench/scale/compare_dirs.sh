#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# compare_dirs.sh WHOLE MERGED: the campaign outputs of an unsharded run and of a merge must be
# byte-identical (every file but timing.txt and plot.log, which hold times). Run by the
# scale tests; exits non-zero with the differing files named.
set -euo pipefail
whole=$1 merged=$2
[[ -s "$whole/report.md" && -s "$whole/summary.csv" ]] || { echo "FAIL: no outputs in $whole"; exit 1; }
n=$(cd "$whole" && find . -type f ! -name timing.txt ! -name plot.log | wc -l)
if ! diff -r -q -x timing.txt -x plot.log "$whole" "$merged"; then
  echo "FAIL: sharded != unsharded ($whole vs $merged)"
  exit 1
fi
echo "identical: $n files (timing.txt and plot.log aside)"
