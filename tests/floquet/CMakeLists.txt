design_test(floquet_expm SOURCES expm_test.cc DEPS design::floquet)
design_test(floquet_floquet SOURCES floquet_test.cc DEPS design::floquet)
# Separate executable: it interposes malloc to count heap allocations in the step loop.
design_test(floquet_no_allocation SOURCES no_allocation_test.cc DEPS design::floquet)
target_include_directories(test_floquet_no_allocation PRIVATE ${PROJECT_SOURCE_DIR}/solvers/floquet/src)
design_test(floquet_long SOURCES floquet_long_test.cc DEPS design::floquet LABELS long)
design_test(floquet_dominant SOURCES dominant_subspace_test.cc DEPS design::floquet)
