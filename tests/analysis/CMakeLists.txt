design_test(analysis_beam_modes SOURCES beam_modes_test.cc DEPS design::analysis)
