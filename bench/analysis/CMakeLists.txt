# Campbell diagram cost against the model size: one speed's damped eigen-solve, the bare dense
# eigen-solve of the same state size as its baseline, and the whole diagram on 1 and 2 threads
# (docs/performance.md, "Campbell diagram").
design_bench(analysis SOURCES campbell_bench.cc DEPS design::analysis)
target_include_directories(bench_analysis PRIVATE ${PROJECT_SOURCE_DIR}/tests)
