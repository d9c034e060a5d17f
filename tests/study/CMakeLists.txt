design_test(study_input SOURCES input_test.cc DEPS design::study)
design_test(study_sweep SOURCES sweep_test.cc DEPS design::study)
