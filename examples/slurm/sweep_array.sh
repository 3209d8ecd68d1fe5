#!/bin/bash
# One `palpate sweep` split over a Slurm job array: array task k of K runs shard k/K (the runs whose index % K is
# k-1) into its own directory SWEEP_DIR/shard-k-of-K, and a follow-up job, started when every task has ended,
# merges the shards into SWEEP_DIR/merged/results.csv (ordered by run index, the same rows as an unsharded sweep).
#
# Submit (from the project's top directory, with palpate built in build/):
#   sbatch --array=1-8 examples/slurm/sweep_array.sh                   # 8 shards of the sweep below
#   sbatch --array=1-8 --export=ALL,SWEEP_DIR=$HOME/sweeps/curv examples/slurm/sweep_array.sh
# The first task submits the merge job itself (sbatch --dependency=afterany on the whole array); to merge by hand:
#   build/examples/palpate sweep-merge --out SWEEP_DIR/merged SWEEP_DIR/shard-*-of-8
#
# The shard count K is the sweep's, not the array's: SHARDS=K if given, else the K of the shard directories already
# in SWEEP_DIR (a resume), else the size of an array numbered 1..K (a first submission). So a resubmitted part of
# the array runs the same shards as the first submission did.
#
# Resume: a task that was cut short (time limit, preemption, node failure) is resumed by resubmitting the same array
# (or only its task: sbatch --array=3 ...). Runs whose SWEEP_DIR/shard-k-of-K/runs/<id>/summary.json exists are
# skipped, and failed presses are retried. The first task of every submission (the lowest index of its array)
# submits the merge job, so a single-task resume merges again when it has finished. The merge refuses to run while
# a shard is missing or lacks rows (it says which); resubmit that task.
#
# Each task runs its presses on the cores Slurm gives it (--cpus-per-task, one press per core; a press needs about
# 100 MB of memory). Every run's seed comes from its inputs, so the split does not change any result.
#SBATCH --job-name=palpate-sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=500M
#SBATCH --time=02:00:00
#SBATCH --output=palpate-sweep-%A_%a.log
set -euo pipefail

PALPATE=${PALPATE:-build/examples/palpate}
SWEEP_DIR=${SWEEP_DIR:-sweeps/generalization}
# The sweep: every task must be given the same options (the run list is expanded from them).
SWEEP_OPTIONS=${SWEEP_OPTIONS:---materials aluminum,neoprene_50a,polyurethane_30a,polyurethane_50oo,polyurethane_30oo \
  --tilts 0:0,10:0,20:0,5:0,15:0 --offsets 0:0,3:-2 --objects slab,sphere:20,cylinder:40 --repeats 2}

# The K of the shard directories already in SWEEP_DIR; empty if there are none, an error if there are two Ks.
existing_shard_count() {
  local counts
  counts=$(find "$SWEEP_DIR" -maxdepth 1 -type d -name 'shard-*-of-*' 2>/dev/null | sed 's/.*-of-//' | sort -u)
  if [[ $(wc -w <<<"$counts") -gt 1 ]]; then
    echo "sweep_array.sh: $SWEEP_DIR holds shards of different counts ($(tr '\n' ' ' <<<"$counts")); set SHARDS=K" >&2
    return 2
  fi
  echo "$counts"
}

if [[ "${1:-}" == "--merge" ]]; then
  # The follow-up step: merge every shard directory of this K.
  K=$2
  shards=()
  for k in $(seq 1 "$K"); do shards+=("$SWEEP_DIR/shard-$k-of-$K"); done
  exec "$PALPATE" sweep-merge --out "$SWEEP_DIR/merged" "${shards[@]}"
fi

: "${SLURM_ARRAY_TASK_ID:?run this script as a Slurm array job: sbatch --array=1-K $0}"
k=$SLURM_ARRAY_TASK_ID
K=${SHARDS:-}
if [[ -z "$K" ]]; then
  K=$(existing_shard_count) || exit 2
fi
if [[ -z "$K" ]]; then
  # A first submission: the array must be 1..K.
  if [[ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 || "${SLURM_ARRAY_TASK_MAX:-}" != "${SLURM_ARRAY_TASK_COUNT:-}" ]]; then
    echo "sweep_array.sh: no shards in $SWEEP_DIR yet and the array is not 1-N (tasks ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}): submit --array=1-K first, or set SHARDS=K" >&2
    exit 2
  fi
  K=$SLURM_ARRAY_TASK_MAX
fi
if ! [[ "$K" =~ ^[1-9][0-9]*$ ]]; then
  echo "sweep_array.sh: the shard count '$K' is not a whole number >= 1 (SHARDS or $SWEEP_DIR/shard-*-of-K)" >&2
  exit 2
fi
# The shard index is the task's (1-based), within the sweep's K.
if (( k < 1 || k > K )); then
  echo "sweep_array.sh: task $k is not a shard of the $K of this sweep: tasks are 1..$K" >&2
  exit 2
fi

if [[ "$k" == "${SLURM_ARRAY_TASK_MIN:-$k}" ]] && [[ -n "${SLURM_ARRAY_JOB_ID:-}" ]]; then
  # afterany: merge even if a task failed, so the merge names the missing runs (resubmit their task, then merge).
  sbatch --dependency=afterany:"$SLURM_ARRAY_JOB_ID" --job-name=palpate-sweep-merge --cpus-per-task=1 \
    --time=00:10:00 --output="palpate-sweep-merge-%j.log" \
    --export=ALL,PALPATE="$PALPATE",SWEEP_DIR="$SWEEP_DIR" "$0" --merge "$K"
fi

# shellcheck disable=SC2086  # SWEEP_OPTIONS is a list of options
exec "$PALPATE" sweep $SWEEP_OPTIONS --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$k/$K" \
  --out "$SWEEP_DIR/shard-$k-of-$K"
