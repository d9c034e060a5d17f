if(TARGET design_hinf)
  design_bench(hinf SOURCES hinf_bench.cc DEPS design::hinf design::parametric design::study)
endif()
if(TARGET bench_hinf)
  # The Configuration II benchmark reads the shipped FMC driveline.
  target_compile_definitions(bench_hinf PRIVATE DESIGN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
