design_test(coupling_dual SOURCES dual_test.cc DEPS design::coupling)
design_test(coupling_fourier SOURCES fourier_test.cc DEPS design::coupling)
design_test(coupling_ncv_kinematics SOURCES ncv_kinematics_test.cc DEPS design::coupling)
design_test(coupling_ncv_periodic_terms SOURCES ncv_periodic_terms_test.cc DEPS design::coupling)
