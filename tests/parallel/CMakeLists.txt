design_test(parallel_distributed_for SOURCES distributed_for_test.cc DEPS design::parallel)
design_test(parallel_distributed_sweep SOURCES distributed_sweep_test.cc DEPS design::study)
design_test(parallel_cost_order SOURCES cost_order_test.cc DEPS design::study)
