if(TARGET design_hinf)
  design_test(hinf_norm SOURCES norm_test.cc DEPS design::hinf)
  design_test(hinf_synthesis SOURCES synthesis_test.cc DEPS design::hinf)
endif()
