#!/bin/sh
# Parallel efficiency and load balance of the sweep engine's scale-out on this machine, as
# docs/performance.md ("Scale-out") reports them: for each of two studies whose points differ in
# cost, one run each — interleaved and repeated, so that all see the same background load — of
#   1 process x 1 thread (the baseline), 1 process x 2 threads,
#   mpirun -n 2 x 1 thread (dynamic schedule, cost order and --order index),
#   two concurrent `design run --shard i/2` processes (the static split) and `design merge`,
# with every CSV checked byte for byte against the one-thread run's
# (bench/parallel/measure_scaling.py). The studies:
#   bench/parallel/uneven_box.toml  a box sweep: 300 Floquet points differing ~120x in cost
#   bench/parallel/uneven_map.toml  a full-box gain map: 9 designs, each a 48-point box
# Prints Markdown (also written to OUT_DIR/scale-out.md) headed by the date, the cores and the
# load average before and after: efficiencies mean something only on an idle machine.
#
#   scripts/measure-scale-out.sh BUILD_DIR [OUT_DIR] [REPEAT]   (defaults: scale-out, 3)
set -eu
BUILD=${1:?usage: scripts/measure-scale-out.sh BUILD_DIR [OUT_DIR] [REPEAT]}
OUT=${2:-scale-out}
REPEAT=${3:-3}
SRC=$(cd "$(dirname "$0")/.." && pwd)
[ -x "$BUILD/studies/design" ] || { echo "no $BUILD/studies/design: build design_cli" >&2; exit 2; }
command -v mpirun > /dev/null || { echo "mpirun not found (apt-get install openmpi-bin)" >&2; exit 2; }
mkdir -p "$OUT"
# OpenMPI refuses root unless told; in a container its single-copy transport can fail.
[ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
{
  echo "Measured $(date -u '+%d %b %Y, %H:%M UTC') with scripts/measure-scale-out.sh, $REPEAT repetitions"
  echo "on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')),"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "(kernel.sched_autogroup_enabled = $(cat /proc/sys/kernel/sched_autogroup_enabled 2>/dev/null || echo n/a):"
  echo "with 1, this session shares the cores with every other busy session whatever its nice value)."
  for study in uneven_box uneven_map; do
    echo
    case $study in
      uneven_box) echo "#### Box sweep: bench/parallel/uneven_box.toml (300 points, ~120x apart in cost)" ;;
      uneven_map) echo "#### Full-box gain map: bench/parallel/uneven_map.toml (9 designs x 48 box points)" ;;
    esac
    echo
    /usr/bin/python3 "$SRC/bench/parallel/measure_scaling.py" "$BUILD" \
      --study "$SRC/bench/parallel/$study.toml" --out "$OUT/$study" --repeat "$REPEAT"
  done
  echo
  echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg), $(date -u '+%H:%M UTC')"
} | tee "$OUT/scale-out.md"
