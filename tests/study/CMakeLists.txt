design_test(study_input SOURCES input_test.cc DEPS design::study)
design_test(study_sweep SOURCES sweep_test.cc DEPS design::study)
design_test(study_amb_input SOURCES amb_input_test.cc DEPS design::study)
