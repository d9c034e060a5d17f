design_test(section_tube SOURCES tube_test.cc DEPS design::section)
design_test(section_torsional_buckling SOURCES torsional_buckling_test.cc DEPS design::section)
