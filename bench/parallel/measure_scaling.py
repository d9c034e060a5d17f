#!/usr/bin/env python3
"""Parallel efficiency and load balance of the sweep engine on this machine, in one run.

Configurations, each run REPEAT times, interleaved so that all see the same background load:
  1x1     one process, one thread: the baseline every ratio is taken to
  1x2     one process, two threads
  2x1     mpirun -n 2, one thread per rank (rank 0 hands out points dynamically, largest
          estimated cost first)
  2x1i    the same in index order (--order index): what the cost model buys
  static  two concurrent `design run --shard i/2` processes, one thread each (index mod 2),
          then `design merge`
on STUDY (default: bench/parallel/uneven_box.toml, a box whose points differ in cost).
Reports median wall times, ratios to 1x1, and for the last repetition the busy seconds per rank
(results.json "run" -> "schedule") and the wall time of each static shard. Every CSV of every
configuration is checked byte for byte against the 1x1 run's.

  bench/parallel/measure_scaling.py BUILD_DIR [--study STUDY] [--out DIR] [--repeat N]
"""
import argparse
import filecmp
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser()
ap.add_argument("build")
ap.add_argument("--study", default=os.path.join(here, "uneven_box.toml"))
ap.add_argument("--out", default="scaling")
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--mpirun", default="mpirun")
args = ap.parse_args()
design = os.path.join(args.build, "studies", "design")
env = dict(os.environ)
if os.geteuid() == 0:
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
os.makedirs(args.out, exist_ok=True)


def run(out, threads, extra=(), prefix=(), ok=(0,)):
    cmd = list(prefix) + [design, "run", args.study, "--no-plots", "--threads", str(threads),
                          "--out", os.path.join(args.out, out)] + list(extra)
    return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True), ok


def finish(p_ok):
    """Waits for the process; returns its end time and CPU seconds (with its children: the
    ranks mpirun started)."""
    p, ok = p_ok
    err = p.stderr.read()
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode not in ok:
        sys.exit(f"{p.args} failed ({p.returncode}):\n{err}")
    return time.monotonic(), usage.ru_utime + usage.ru_stime


def timed(*procs):
    """Wall time of the slowest, and (end, CPU seconds) of each process."""
    t0 = time.monotonic()
    started = [run(*a, **k) for a, k in procs]
    ends = [finish(s) for s in started]
    return max(e - t0 for e, _ in ends), [(e - t0, c) for e, c in ends]


def load():
    return " ".join(open("/proc/loadavg").read().split()[:3])


def schedule(out, key):
    runinfo = json.load(open(os.path.join(args.out, out, "results.json")))["run"]
    total = None
    for s in runinfo["schedule"]:
        v = s.get(key, [])
        total = v if total is None else [a + b for a, b in zip(total, v)]
    return total or []


def sweep_wall(out):
    runinfo = json.load(open(os.path.join(args.out, out, "results.json")))["run"]
    return sum(s["wall_s"] for s in runinfo["schedule"])


walls = {k: [] for k in ("1x1", "1x2", "2x1", "2x1i", "static", "merge")}
cpus = {k: [] for k in walls}
shard_walls = []
print(f"load average before: {load()}", flush=True)
for rep in range(args.repeat):
    for d in ("a", "b", "c", "ci", "s0", "s1", "m"):
        shutil.rmtree(os.path.join(args.out, d), ignore_errors=True)
    for name, job in (("1x1", [(("a", 1), {})]), ("1x2", [(("b", 2), {})]),
                      ("2x1", [(("c", 1), {"prefix": (args.mpirun, "-n", "2")})]),
                      ("2x1i", [(("ci", 1), {"prefix": (args.mpirun, "-n", "2"),
                                             "extra": ("--order", "index")})]),
                      ("static", [(("s0", 1), {"extra": ("--shard", "0/2"), "ok": (3,)}),
                                  (("s1", 1), {"extra": ("--shard", "1/2"), "ok": (3,)})])):
        wall, ends = timed(*job)
        walls[name].append(wall)
        cpus[name].append(sum(c for _, c in ends))
        if name == "static":
            shard_walls = ends
    t0 = time.monotonic()
    p = subprocess.run([design, "merge", args.study, os.path.join(args.out, "s0"),
                        os.path.join(args.out, "s1"), "--no-plots", "--out",
                        os.path.join(args.out, "m")], env=env, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(p.stderr)
    walls["merge"].append(time.monotonic() - t0)
    for f in os.listdir(os.path.join(args.out, "a")):
        if f.endswith(".csv"):
            for d in ("b", "c", "ci", "m"):
                if not filecmp.cmp(os.path.join(args.out, "a", f), os.path.join(args.out, d, f),
                                   shallow=False):
                    sys.exit(f"{d}/{f} differs from the one-thread run")
    print(f"repetition {rep + 1}: " + ", ".join(f"{k} {v[-1]:.2f} s" for k, v in walls.items()) +
          f"; load {load()}", flush=True)
print(f"load average after: {load()}")
med = {k: statistics.median(v) for k, v in walls.items()}
base = med["1x1"]
print()
print(f"| configuration | wall [s], median of {args.repeat} | speed-up vs 1x1 | efficiency | "
      "CPU [s] of all its processes (median) |")
print("|---|---|---|---|---|")
for name, label, workers in [("1x1", "1 process x 1 thread", 1),
                             ("1x2", "1 process x 2 threads", 2),
                             ("2x1", "2 ranks x 1 thread (mpirun, dynamic, cost order)", 2),
                             ("2x1i", "2 ranks x 1 thread (mpirun, dynamic, index order)", 2),
                             ("static", "2 x `--shard i/2` (static), before the merge", 2)]:
    s = base / med[name]
    print(f"| {label} | {med[name]:.2f} | {s:.2f} | {s / workers:.2f} | "
          f"{statistics.median(cpus[name]):.2f} |")
print(f"| `design merge` of the 2 shards | {med['merge']:.2f} | | |")
print()
for d, name in (("c", "2x1 cost order"), ("ci", "2x1 index order")):
    print(f"{name}: busy seconds per rank: " +
          ", ".join(f"{b:.2f}" for b in schedule(d, "busy_s")) + "; CPU seconds per rank: " +
          ", ".join(f"{b:.2f}" for b in schedule(d, "cpu_s")) + "; points per rank: " +
          ", ".join(str(p) for p in schedule(d, "points")) + "; sweep wall " +
          f"{sweep_wall(d):.2f} s")
print("1x2 busy seconds per thread: " +
      ", ".join(f"{b:.2f}" for b in schedule("b", "busy_s_per_thread")) +
      "; CPU: " + ", ".join(f"{b:.2f}" for b in schedule("b", "cpu_s_per_thread")))
print("1x1 sweep CPU seconds: " + ", ".join(f"{b:.2f}" for b in schedule("a", "cpu_s_per_thread")))
print("static: per shard (wall s, CPU s of the whole process): " +
      ", ".join(f"({t:.2f}, {c:.2f})" for t, c in shard_walls))
