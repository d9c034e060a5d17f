# H∞ synthesis, H∞ norm and transmission zeros (issue 18; thesis Ch. 5.4) on SLICOT from
# Debian (libslicot-dev 5.0, Fortran 77): SB10FD (synthesis; SB10AD is avoided, see src/synthesis.cc), AB13DD (norm), AB08ND (zeros).
# SLICOT ships no C header: src/slicot.h declares the routines, and it stays PRIVATE (no SLICOT
# symbol reaches a public header). The independent checks (closed loop, Hamiltonian bisection
# norm) are Eigen only. Installed, the static library names the plain `slicot` library (as
# design_harmonic names umfpack), so the package config need not find SLICOT.
find_library(DESIGN_SLICOT_LIBRARY slicot)
if(NOT DESIGN_SLICOT_LIBRARY)
  message(FATAL_ERROR "design: SLICOT not found: apt-get install libslicot-dev (scripts/install-deps.sh)")
endif()
add_library(design_slicot_lib UNKNOWN IMPORTED)
set_target_properties(design_slicot_lib PROPERTIES IMPORTED_LOCATION ${DESIGN_SLICOT_LIBRARY})
design_library(hinf INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/state_space.cc src/norm.cc src/zeros.cc src/synthesis.cc src/parameter_margin.cc
  PUBLIC_DEPS design_core Eigen3::Eigen
  PRIVATE_DEPS $<BUILD_INTERFACE:design_slicot_lib> $<INSTALL_INTERFACE:slicot>)
