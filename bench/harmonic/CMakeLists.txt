# Harmonic balance of the periodic Configuration I loop against the time integration of the same
# steady state, in the same run (docs/performance.md, "Harmonic balance").
design_bench(harmonic SOURCES harmonic_bench.cc DEPS design::study design::robust design::harmonic)
