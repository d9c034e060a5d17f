#!/bin/sh
# One study as a Slurm job array of independent `--shard i/N` runs, joined by `design merge`.
# No MPI needed; the split is static (point index mod N), so shards whose points cost more
# finish later: prefer scripts/slurm-mpi.sh where MPI is available (docs/performance.md
# compares the two).
#
#   jid=$(sbatch --parsable --array=0-15 --cpus-per-task=8 scripts/slurm-shards.sh STUDY.toml OUT)
#   sbatch --dependency=afterok:$jid --wrap "design merge STUDY.toml OUT/shard_* --out OUT/merged"
#
# Task i writes OUT/shard_i; resubmitting a failed task (sbatch --array=i ...) continues its
# journals (--resume). The array's size is the shard count N: every task must see the same N.
#
# Environment: DESIGN (the program, default: design on PATH), EXTRA (more `design run` options).
#SBATCH --job-name=design-shards
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=24:00:00
#SBATCH --output=design-shard-%A_%a.log
set -eu
STUDY=${1:?usage: sbatch --array=0-(N-1) scripts/slurm-shards.sh STUDY.toml OUT}
OUT=${2:?usage: sbatch --array=0-(N-1) scripts/slurm-shards.sh STUDY.toml OUT}
DESIGN=${DESIGN:-design}
I=${SLURM_ARRAY_TASK_ID:?submit as a job array (sbatch --array=0-15 ...)}
N=${SLURM_ARRAY_TASK_COUNT:?submit as a job array (sbatch --array=0-15 ...)}
THREADS=${SLURM_CPUS_PER_TASK:-1}
DIR="$OUT/shard_$I"
RESUME=""
if ls "$DIR"/journal-*.jsonl >/dev/null 2>&1; then RESUME="--resume"; fi
mkdir -p "$OUT"
# Exit code 3 is also a shard's normal end ("its slice of every sweep is done"): that is
# success for the array; an interrupted shard (3 too, saying "interrupted") stays a failure.
ERR="$OUT/shard_$I.err"
set +e
# shellcheck disable=SC2086
"$DESIGN" run "$STUDY" --shard "$I/$N" --out "$DIR" --threads "$THREADS" $RESUME ${EXTRA:-} \
  2>"$ERR"
code=$?
set -e
cat "$ERR" >&2
if [ "$code" -eq 3 ] && grep -q "its slice of every sweep" "$ERR"; then code=0; fi
exit "$code"
