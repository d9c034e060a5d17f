#!/bin/sh
# One study on several nodes as one MPI job: rank 0 hands out the points of every sweep (and the
# starts of every multistart) to whichever rank asks (largest cost first where the study has a
# cost model), writes the one journal per sweep as results arrive (every box point of a
# full-box map's designs, every evaluation of an optimiser), and the output folder at the end.
#
#   sbatch --nodes=4 --cpus-per-task=32 scripts/slurm-mpi.sh STUDY.toml OUT_DIR
#
# One rank per node, its threads on the node's cores (--cpus-per-task). OUT_DIR is written by
# rank 0 only (the first node): it need not be on a shared file system, but the study file must
# be readable on every node. The job is resumable: submitted again (or requeued after a time
# limit or a node failure) with journals in OUT_DIR it continues them (--resume), recomputing
# only the points they lack. Size the job with docs/performance.md ("Sizing a cluster job").
#
# Environment: DESIGN (the program, default: design on PATH), EXTRA (more `design run` options,
# e.g. "--no-plots").
#SBATCH --job-name=design-mpi
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=8
#SBATCH --time=24:00:00
#SBATCH --requeue
#SBATCH --output=design-mpi-%j.log
set -eu
STUDY=${1:?usage: sbatch scripts/slurm-mpi.sh STUDY.toml OUT_DIR}
OUT=${2:?usage: sbatch scripts/slurm-mpi.sh STUDY.toml OUT_DIR}
DESIGN=${DESIGN:-design}
THREADS=${SLURM_CPUS_PER_TASK:-1}
RESUME=""
# Sweep journals, or an optimiser's histories (all an optimisation interrupted before its first
# sweep leaves), are checked against the study's inputs before use.
for f in "$OUT"/journal-*.jsonl "$OUT"/history*.jsonl; do
  if [ -e "$f" ]; then RESUME="--resume"; fi
done
# --bind-to none: each rank starts its own threads over the node's cores.
# shellcheck disable=SC2086
exec mpirun --map-by ppr:1:node --bind-to none \
  "$DESIGN" run "$STUDY" --out "$OUT" --threads "$THREADS" $RESUME ${EXTRA:-}
