# Configuration I robust-stability maps: brute force against the verdict-only early stop and the
# boundary tracer, in the same run (docs/performance.md, "Robust maps").
design_bench(robust SOURCES robust_bench.cc DEPS design::study design::robust)
