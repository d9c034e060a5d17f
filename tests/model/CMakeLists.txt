design_test(model_shaft_element SOURCES shaft_element_test.cc DEPS design::model)
design_test(model_rotor_model SOURCES rotor_model_test.cc DEPS design::model design::analysis)
design_test(model_foundation SOURCES foundation_test.cc DEPS design::model design::analysis)
design_test(model_static_load SOURCES static_load_test.cc DEPS design::model)
