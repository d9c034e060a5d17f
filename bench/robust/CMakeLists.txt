# Configuration I robust-stability maps: brute force against the verdict-only early stop and the
# boundary tracer, in the same run (docs/performance.md, "Robust maps").
design_bench(robust SOURCES robust_bench.cc DEPS design::study design::robust)
# The time-domain simulation of the PID + sampled MHAVC loop against a general-purpose stiff
# integrator (Boost.odeint's Rosenbrock 4, header-only; skipped without Boost) in the same run.
find_package(Boost QUIET)
if(Boost_FOUND)
  design_bench(avc_simulation SOURCES avc_simulation_bench.cc DEPS design::study design::robust
    Boost::headers)
else()
  message(STATUS "bench_avc_simulation: Boost headers not found, benchmark not built")
endif()
