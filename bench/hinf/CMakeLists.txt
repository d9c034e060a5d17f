if(TARGET design_hinf)
  design_bench(hinf SOURCES hinf_bench.cc DEPS design::hinf)
endif()
