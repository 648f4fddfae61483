#!/bin/bash
# SPDX-License-Identifier: MIT
# A dock_bench campaign as a Slurm job array: array task K runs shard K of N (docs/scale.md).
#   sbatch --array=1-N hil_tests/bench/scale/dock_bench.sbatch N OUT_ROOT SET [campaign options]
#   (a resumed set: sbatch --array=3,7 ... with the same N, OUT_ROOT, SET and options)
#   then: dock_bench progress OUT_ROOT; dock_bench merge OUT_ROOT --out OUT
# Shard K writes OUT_ROOT/shard-K (OUT_ROOT on a file system that every node and the merge see).
# Each task runs its trials on --cpus-per-task threads (do not pass --jobs in the options).
# DOCK_BENCH: the dock_bench binary (default: dock_bench on PATH; the job inherits the
# submitting shell's environment).
#SBATCH --job-name=dock_bench
#SBATCH --cpus-per-task=1
#SBATCH --output=dock_bench-%A_%a.out
set -euo pipefail
if (($# < 3)); then
  echo "usage: sbatch --array=1-N $0 N OUT_ROOT SET [campaign options]" >&2
  exit 2
fi
N=$1
ROOT=$2
shift 2
K=${SLURM_ARRAY_TASK_ID:?not a job array task: submit with sbatch --array=1-$N}
exec "${DOCK_BENCH:-dock_bench}" campaign "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$K/$N" --out "$ROOT/shard-$K"
