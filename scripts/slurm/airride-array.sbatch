#!/usr/bin/env bash
# One shard of an airride batch, as one task of a Slurm job array.
#
#   sbatch --array=0-$((N-1)) [--cpus-per-task=C] scripts/slurm/airride-array.sbatch OUT BATCH-ARGS...
#
# (scripts/slurm/submit does this, checks OUT first and queues the merge job.) Array task T runs
#   airride batch BATCH-ARGS... --shard $((T+1))/N --jobs ${SLURM_CPUS_PER_TASK:-1} --out OUT/shards/$((T+1))
# with N = $SLURM_ARRAY_TASK_COUNT, so the array must be 0-(N-1) with no step. To re-run some
# shards of an N-way batch (e.g. --array=2), set AIRRIDE_SHARD_COUNT=N (sbatch --export=ALL,AIRRIDE_SHARD_COUNT=N).
#
# Environment: AIRRIDE, the airride binary (default: `airride` on PATH; it must exist at the same
# path on every node); AIRRIDE_BATCH_IDENTITY, the identity the batch must have (submit sets it:
# a shard whose batch.json says otherwise, e.g. because relative scenario paths resolved from
# another directory, fails).
#
# Exit status: airride batch's (1 when a run of the shard failed: its rows are marked failed in
# OUT/shards/K/summary.*; 2 bad input; 130/143/129 interrupted), or 2 for bad usage here. A
# non-zero status fails the array task, so a merge job queued with --dependency=afterok never runs.
#SBATCH --job-name=airride-shard
#SBATCH --ntasks=1
set -euo pipefail

die() {
    echo "airride-array: error: $*" >&2
    exit 2
}

[[ $# -ge 2 ]] || die "usage: sbatch --array=0-(N-1) airride-array.sbatch OUT BATCH-ARGS... (see scripts/slurm/submit)"
out=$1
shift
[[ -n ${SLURM_ARRAY_TASK_ID:-} ]] || die "SLURM_ARRAY_TASK_ID is not set: submit this script as a job array (sbatch --array=0-(N-1))"
task=$SLURM_ARRAY_TASK_ID
[[ $task =~ ^[0-9]+$ ]] || die "SLURM_ARRAY_TASK_ID=$task is not a number"

if [[ -n ${AIRRIDE_SHARD_COUNT:-} ]]; then
    count=$AIRRIDE_SHARD_COUNT
    [[ $count =~ ^[1-9][0-9]*$ ]] || die "AIRRIDE_SHARD_COUNT=$count is not a positive number"
else
    count=${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is not set}
    # --shard K/N needs the tasks 0..N-1 exactly; another range would run wrong or duplicate slices.
    if [[ ${SLURM_ARRAY_TASK_MIN:-0} != 0 || ${SLURM_ARRAY_TASK_MAX:-$((count - 1))} != $((count - 1)) ]]; then
        die "the array is ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX} with $count tasks, but shards need --array=0-$((count - 1)) (to re-run some shards of an N-way batch, set AIRRIDE_SHARD_COUNT=N)"
    fi
fi
((task < count)) || die "array task $task is outside the $count shards (tasks 0-$((count - 1)))"

shard=$((task + 1))
dir=$out/shards/$shard
airride=${AIRRIDE:-airride}
jobs=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$out/shards"

echo "airride-array: shard $shard/$count on $(hostname) with $jobs thread(s) into $dir"
status=0
"$airride" batch "$@" --shard "$shard/$count" --jobs "$jobs" --out "$dir" || status=$?

if [[ -n ${AIRRIDE_BATCH_IDENTITY:-} && -f $dir/batch.json ]]; then
    got=$(sed -n 's/^ *"identity": *"\([^"]*\)".*/\1/p' "$dir/batch.json")
    if [[ $got != "$AIRRIDE_BATCH_IDENTITY" ]]; then
        echo "airride-array: error: $dir/batch.json has identity $got but the submitted batch is $AIRRIDE_BATCH_IDENTITY (was the job started in another directory than the submission, so that relative scenario paths differ?)" >&2
        exit 2
    fi
fi
if ((status != 0)); then
    echo "airride-array: error: shard $shard/$count: airride batch exited $status; its summary ($dir/summary.csv) marks the failed runs; a merge queued with afterok will not run" >&2
fi
exit "$status"
