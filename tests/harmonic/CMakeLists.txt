design_test(harmonic_balance SOURCES harmonic_balance_test.cc DEPS design::harmonic design::floquet)
