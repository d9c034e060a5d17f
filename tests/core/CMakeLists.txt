design_test(core_golden_section SOURCES golden_section_test.cc DEPS design::core)
