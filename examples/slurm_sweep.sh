#!/bin/bash
# Runs a keel sweep on a Slurm cluster: one array task per shard, then a merge job that
# joins the shards into the same files as one local run (cases.csv, operability.csv,
# workability.json, plots).
#
# Usage (from the repository, with keel built: cargo build --release):
#   examples/slurm_sweep.sh scenes/aframe_lift_sweep.json results/sweep 16
# Each shard writes results/sweep.shards/shard_<i>/; the merge writes results/sweep/.
# A shard that was killed can be rerun with the same command: --resume skips its done cases.
set -euo pipefail
SWEEP=${1:?sweep file}
OUT=${2:?output folder}
SHARDS=${3:-8}
KEEL=${KEEL:-$(pwd)/target/release/keel}
PARTS="$OUT.shards"
mkdir -p "$PARTS"

# The array: task i runs part i of N on the cores Slurm gives it.
ARRAY=$(sbatch --parsable --array=0-$((SHARDS - 1)) --job-name=keel-sweep \
  --cpus-per-task="${CPUS:-4}" --output="$PARTS/slurm-%A_%a.out" --wrap \
  "\"$KEEL\" sweep \"$SWEEP\" --shard \$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT \
     --jobs \$SLURM_CPUS_PER_TASK --resume --quiet --out \"$PARTS/shard_\$SLURM_ARRAY_TASK_ID\"")

# The merge runs once every task of the array has succeeded.
DIRS=$(for i in $(seq 0 $((SHARDS - 1))); do printf '%s ' "$PARTS/shard_$i"; done)
sbatch --dependency=afterok:"$ARRAY" --job-name=keel-merge --output="$PARTS/slurm-merge-%j.out" \
  --wrap "\"$KEEL\" sweep --merge $DIRS --out \"$OUT\""
echo "submitted array $ARRAY ($SHARDS shards) and its merge into $OUT"
