# Evaluations per second of the parallel batch evaluator (design/optimize/batch.h).
design_bench(optimize_batch SOURCES batch_bench.cc DEPS design::optimize)
# Evaluations per second of the pid_optimization study's evaluator (Configuration I, 20 modes),
# the library's design/parametric/config1_pid.h.
design_bench(optimize_pid_evaluator SOURCES pid_evaluator_bench.cc
  DEPS design::study design::parametric design::optimize design::robust)
# What the per-design memo of the box evaluators saves on the joint (kp, kd, w_eff) problem.
design_bench(optimize_design_memo SOURCES design_memo_bench.cc
  DEPS design::study design::parametric design::optimize)
# Evaluations per second of every built-in design-layer evaluator.
design_bench(optimize_evaluator_rate SOURCES evaluator_rate_bench.cc
  DEPS design::study design::parametric design::optimize)
if(TARGET bench_optimize_evaluator_rate)
  target_compile_definitions(bench_optimize_evaluator_rate PRIVATE
    DESIGN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
