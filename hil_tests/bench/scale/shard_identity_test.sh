#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# shard_identity_test.sh DOCK_BENCH SET N [campaign options]: runs the campaign SET whole (2
# jobs) and as N shards (shard K with K jobs, so neither N nor the job count can matter), merges
# the shards and requires every output file (report, summary, samples, trial logs, plots) to be
# byte-identical. Then checks resumability: a merge with a shard removed fails naming it (exit 3),
# re-running that shard alone completes the set.
set -euo pipefail
DB=$1 SET=$2 N=$3
shift 3
HERE="$(cd "$(dirname "$0")" && pwd)"
T=$(mktemp -d "${TMPDIR:-/tmp}/airdock-shard.XXXXXX")
trap 'rm -rf "$T"' EXIT

"$DB" campaign "$SET" "$@" --jobs 2 --out "$T/whole" > "$T/whole.log"
tail -1 "$T/whole.log"
for ((k = 1; k <= N; k++)); do
  "$DB" campaign "$SET" "$@" --jobs $(( (k - 1) % 3 + 1 )) --shard "$k/$N" --out "$T/shards/shard-$k" \
    > "$T/shard-$k.log"
  tail -1 "$T/shard-$k.log"
done
"$DB" progress "$T/shards"
"$DB" merge "$T/shards" --out "$T/merged" > "$T/merge.log"
grep -E '^merged ' "$T/merge.log"
tail -1 "$T/merge.log"
[[ "$(tail -1 "$T/whole.log")" == "$(tail -1 "$T/merge.log")" ]] || { echo "FAIL: verdict lines differ"; exit 1; }
"$HERE/compare_dirs.sh" "$T/whole" "$T/merged"

# Resumable: a lost shard is named, and re-running it alone completes the set.
lost=$(( N > 1 ? 2 : 1 ))
rm -rf "$T/shards/shard-$lost"
set +e
"$DB" merge "$T/shards" --out "$T/merged2" --no-plots > "$T/merge2.log" 2> "$T/merge2.err"
rc=$?
set -e
cat "$T/merge2.err"
[[ $rc -eq 3 ]] || { echo "FAIL: merge with shard $lost missing exited $rc, not 3"; exit 1; }
grep -q "shard $lost/$N: missing" "$T/merge2.err" || { echo "FAIL: the missing shard is not named"; exit 1; }
"$DB" campaign "$SET" "$@" --jobs 2 --shard "$lost/$N" --out "$T/shards/shard-$lost" > /dev/null
"$DB" merge "$T/shards" --out "$T/merged2" > /dev/null
"$HERE/compare_dirs.sh" "$T/whole" "$T/merged2"
echo "PASS: $SET as $N shards == unsharded, byte for byte"
