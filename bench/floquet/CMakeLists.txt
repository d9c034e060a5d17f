# Floquet benchmarks: each method against the DOPRI reference in the same run, plus the
# machine's single-core GEMM rate as the yardstick for the step loop. Built with the project's
# Release flags (-O3 -DNDEBUG); see docs/performance.md for why not -march=native.
design_bench(floquet SOURCES floquet_bench.cc DEPS design::floquet)
target_include_directories(bench_floquet PRIVATE ${PROJECT_SOURCE_DIR}/tests)
