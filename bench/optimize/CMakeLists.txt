# Evaluations per second of the parallel batch evaluator (design/optimize/batch.h).
design_bench(optimize_batch SOURCES batch_bench.cc DEPS design::optimize)
# Evaluations per second of the pid_optimization study's evaluator (Configuration I, 20 modes);
# its model lives in the study kind's internal header.
design_bench(optimize_pid_evaluator SOURCES pid_evaluator_bench.cc
  DEPS design::study design::optimize design::robust)
if(TARGET bench_optimize_pid_evaluator)
  target_include_directories(bench_optimize_pid_evaluator PRIVATE
    ${PROJECT_SOURCE_DIR}/libdesign/src/study/kinds)
endif()
