design_test(analysis_beam_modes SOURCES beam_modes_test.cc DEPS design::analysis)
design_test(analysis_rotor_dynamics SOURCES rotor_dynamics_test.cc DEPS design::analysis)
design_test(analysis_modal_reduction SOURCES modal_reduction_test.cc DEPS design::analysis)
design_test(analysis_statics SOURCES statics_test.cc DEPS design::analysis)
