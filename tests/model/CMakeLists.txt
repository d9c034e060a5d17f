design_test(model_shaft_element SOURCES shaft_element_test.cc DEPS design::model)
design_test(model_rotor_model SOURCES rotor_model_test.cc DEPS design::model design::analysis)
