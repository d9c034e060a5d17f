design_test(parallel_distributed_for SOURCES distributed_for_test.cc DEPS design::parallel)
