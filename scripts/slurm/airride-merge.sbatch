#!/usr/bin/env bash
# Joins the shards of an airride batch run by airride-array.sbatch:
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/airride-merge.sbatch OUT N
#
# runs `airride merge --out OUT/merged OUT/shards/K...` over the shard folders 1..N that exist
# (airride merge itself refuses, with exit 2, a missing shard, naming it, and shards of another
# batch), so OUT/merged/summary.{csv,json,md} is the unsharded batch's summary byte for byte.
#
# Environment: AIRRIDE, the airride binary (default: `airride` on PATH).
# Exit status: airride merge's (0; 1 when a merged run failed or a file could not be written;
# 2 refused), or 2 for bad usage here.
#SBATCH --job-name=airride-merge
#SBATCH --ntasks=1
set -euo pipefail

die() {
    echo "airride-merge: error: $*" >&2
    exit 2
}

[[ $# -eq 2 ]] || die "usage: sbatch [--dependency=afterok:ARRAY_JOB_ID] airride-merge.sbatch OUT N"
out=$1
count=$2
[[ $count =~ ^[1-9][0-9]*$ ]] || die "N=$count is not a positive number of shards"
[[ -d $out/shards ]] || die "$out/shards does not exist: no shard has run (did the array job run in another directory?)"

dirs=()
for ((k = 1; k <= count; k++)); do
    # Only the folders that hold a finished shard: airride merge then names the missing K.
    if [[ -f $out/shards/$k/batch.json ]]; then
        dirs+=("$out/shards/$k")
    fi
done
((${#dirs[@]} > 0)) || die "none of the $count shards in $out/shards has a batch.json: no shard finished"

airride=${AIRRIDE:-airride}
echo "airride-merge: ${#dirs[@]} of $count shards into $out/merged"
exec "$airride" merge --out "$out/merged" "${dirs[@]}"
