#!/bin/bash
# One shard of a helicam sweep per task of a Slurm job array (docs/batch.md, "Running a sweep on Slurm").
#
# Array task K of N runs the jobs whose 0-based index i in the batch has i % N == K - 1 and writes them to
# $OUT/shard-K; helicam batch-merge then joins the shards into the summary an unsharded run writes. The array
# must be 1-N (all indexes from 1, no step), which the script checks.
#
#   export HELICAM=/path/to/helicam JOBS="samples/d2.toml" SWEEPS="design.lambda=0.6:0.7:0.05" OUT=$PWD/sweep
#   mkdir -p "$OUT"
#   id=$(sbatch --parsable --array=1-3 --export=ALL samples/slurm/sweep.sbatch)
#   sbatch --dependency=afterany:$id --export=ALL --output="$OUT/merge.out" \
#     --wrap='"$HELICAM" batch-merge "$OUT"/shard-* --out "$OUT/merged"'
#
# Settings come from the environment of sbatch (--export=ALL, the default):
#   HELICAM  the helicam executable (default: helicam on PATH)
#   JOBS     job files, separated by spaces, relative to the submission directory or absolute
#   SWEEPS   sweeps KEY=START:STOP:STEP, separated by spaces (may be empty)
#   OUT      output folder, on a file system every node sees (default: ./sweep)
#   HELICAM_BATCH_ARGS  further arguments for helicam batch (e.g. "--jobs 2")
#   SHARD_COUNT  N, when the array is not 1-N (rerunning some shards: SHARD_COUNT=8 sbatch --array=3,5 ...)
# Each task uses the CPUs Slurm gives it (--cpus-per-task) as helicam's threads.
#SBATCH --job-name=helicam-sweep
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

HELICAM=${HELICAM:-helicam}
JOBS=${JOBS:?set JOBS to the job files of the batch}
SWEEPS=${SWEEPS-}
OUT=${OUT:-sweep}

if [[ -z ${SLURM_ARRAY_TASK_ID-} ]]; then
  echo "sweep.sbatch: not an array task; submit with sbatch --array=1-N" >&2
  exit 2
fi
K=$SLURM_ARRAY_TASK_ID
if [[ -n ${SHARD_COUNT-} ]]; then
  N=$SHARD_COUNT # rerunning some shards of an N-task sweep, e.g. SHARD_COUNT=8 sbatch --array=3,5 ...
elif [[ $SLURM_ARRAY_TASK_MIN -eq 1 && $SLURM_ARRAY_TASK_MAX -eq $SLURM_ARRAY_TASK_COUNT ]]; then
  N=$SLURM_ARRAY_TASK_COUNT
else
  echo "sweep.sbatch: the array must be 1-N without gaps (got $SLURM_ARRAY_TASK_MIN-$SLURM_ARRAY_TASK_MAX," \
    "$SLURM_ARRAY_TASK_COUNT tasks), or SHARD_COUNT must give N" >&2
  exit 2
fi

read -r -a jobs <<<"$JOBS"
sweeps=()
for s in $SWEEPS; do sweeps+=(--sweep "$s"); done
read -r -a extra <<<"${HELICAM_BATCH_ARGS-}"

echo "sweep.sbatch: shard $K/$N on $(hostname -s), ${SLURM_CPUS_PER_TASK:-1} threads"
# --plot none: a shard's plot would show only its own jobs; batch-merge draws the sweep's.
exec "$HELICAM" batch "${jobs[@]}" "${sweeps[@]}" "${extra[@]}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --plot none --shard "$K/$N" --out "$OUT/shard-$K"
