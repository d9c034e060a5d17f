# Evaluations per second of the parallel batch evaluator (design/optimize/batch.h).
design_bench(optimize_batch SOURCES batch_bench.cc DEPS design::optimize)
