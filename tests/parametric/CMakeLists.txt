design_test(parametric_builder SOURCES builder_test.cc DEPS design::parametric design::analysis)
design_test(parametric_shipped SOURCES shipped_laminate_test.cc DEPS design::study design::parametric design::analysis)
design_test(parametric_design_problem SOURCES design_problem_test.cc DEPS design::parametric)
design_test(parametric_design_optimization_study SOURCES design_optimization_study_test.cc DEPS design::study)
