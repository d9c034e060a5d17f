#!/bin/sh
# Measures the cost model of the Fig. 4.3 map (studies/robust/config1_pid_fig43.toml): CPU
# seconds per Floquet point of its operating box by kind of point (shaft speed x misalignment,
# each at the box's two extreme load torques), on a small subset, one thread, so that a user can
# size a cluster job: a design of the map costs the sum over its ~2300 box points, the map 1600
# designs of that (docs/performance.md, "Sizing a cluster job").
#
#   scripts/measure-point-cost.sh BUILD_DIR [OUT_DIR]     (default OUT_DIR: cost-model)
#   FULL_BOX=1 scripts/measure-point-cost.sh BUILD_DIR   (also one design over its full box)
#
# Each kind is a study derived from the Fig. 4.3 file ([box] replaced, no [map]); the time per
# point is the sweep's CPU time from results.json ("run" -> "schedule"), which leaves out the
# model set-up and, being CPU time, does not grow when other work shares the cores. Prints a
# Markdown table; the machine's load average goes to stderr with it.
set -eu
BUILD=${1:?usage: scripts/measure-point-cost.sh BUILD_DIR [OUT_DIR]}
OUT=${2:-cost-model}
SRC=$(cd "$(dirname "$0")/.." && pwd)
DESIGN="$BUILD/studies/design"
FIG43="$SRC/studies/robust/config1_pid_fig43.toml"
SPEEDS_RPM=${SPEEDS_RPM:-"0 102 510 1020 2551 5000"}
MISALIGNMENTS_DEG=${MISALIGNMENTS_DEG:-"0 4 8"}
mkdir -p "$OUT"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
printf '| speed [RPM] |'
for m in $MISALIGNMENTS_DEG; do printf ' %s° [CPU s/point] |' "$m"; done
printf '\n|---|'
for m in $MISALIGNMENTS_DEG; do printf -- '---|'; done
printf '\n'
for s in $SPEEDS_RPM; do
  printf '| %s |' "$s"
  for m in $MISALIGNMENTS_DEG; do
    study="$OUT/kind_${s}rpm_${m}deg.toml"
    python3 - "$FIG43" "$study" "$s" "$m" <<'PY'
import re, sys
src, dst, speed, mis = sys.argv[1:]
text = open(src).read()
# Drop the [box] and [map] tables (up to the next table), then state the one-kind box.
text = re.sub(r"^\[(box|map)\][^\[]*", "", text, flags=re.M)
text += (f"\n[box]\nspeed_rpm = [{speed}]\nload_torque_Nm = [0, 2500]\n"
         f"misalignment_deg = [{mis}]\nrefine_speeds = false\n")
open(dst, "w").write(text)
PY
    rm -rf "$OUT/run_${s}_${m}"
    "$DESIGN" run "$study" --threads 1 --no-plots --out "$OUT/run_${s}_${m}" 2>/dev/null ||
      { printf ' failed |'; continue; }
    python3 - "$OUT/run_${s}_${m}/results.json" <<'PY'
import json, sys
run = json.load(open(sys.argv[1]))["run"]
cpu = sum(sum(s.get("cpu_s_per_thread", s.get("cpu_s", []))) for s in run["schedule"])
points = sum(s["computed"] for s in run["schedule"])
print(f" {cpu / points:.3g} |", end="")
PY
  done
  printf '\n'
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
[ -n "${FULL_BOX:-}" ] || exit 0

# FULL_BOX=1: also the design point over the study's full box, refined at its combination
# speeds (95 speeds x 5 torques x 9 misalignments = 4275 points), one thread: what one design
# of the map costs point by point (the map's evaluator decides verdicts first and refines only
# the worst points, so its designs cost at most this). Several CPU minutes.
echo "load average before the full box: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
study="$OUT/full_box.toml"
python3 - "$FIG43" "$study" <<'PY'
import re, sys
src, dst = sys.argv[1:]
open(dst, "w").write(re.sub(r"^\[map\][^\[]*", "", open(src).read(), flags=re.M))
PY
rm -rf "$OUT/run_full_box"
"$DESIGN" run "$study" --threads 1 --no-plots --out "$OUT/run_full_box" 2>"$OUT/full_box.log"
python3 - "$OUT/run_full_box/results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for s in r["run"]["schedule"]:
    cpu = sum(s.get("cpu_s_per_thread", s.get("cpu_s", [])))
    print(f"{s['sweep']}: {s['computed']} points, {cpu:.1f} CPU s, "
          f"{cpu / s['computed']:.4g} CPU s per point")
PY
echo "load average after the full box: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
